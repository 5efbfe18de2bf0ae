// The NASA-TLX questionnaire as the participant sees it in the session app:
// first the six rating scales (0-100 in steps of 5, official anchors; no mark
// until the participant places one), then, when the protocol asks for the
// weighted TLX, the 15 pairwise comparisons one at a time in a seeded order
// with seeded sides, then a submit step. It reports done only with a
// response that study::validate_tlx accepted. Draws with Dear ImGui into the
// current frame (call draw() between ImGui::NewFrame and ImGui::Render); it
// makes no GL calls and does not touch the session or the database: the app
// records response() with presentation_record() through
// study::Session::record_tlx, which stores both together.
//
// Mouse: click or drag on a scale's line; click a side of a pair; buttons.
// Keyboard: Up/Down or Tab/Shift+Tab choose a scale; Left/Right move its mark
// by 5 (the first press on an empty scale puts the mark at 50); Home/End put
// it at 0/100; Enter goes to the next scale and, on "Continue", submits the
// ratings. In a pair, Left/Right choose that side and go on; Backspace goes
// back one step. On the last step Enter submits.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "study/app/ui/screen.hpp"
#include "study/app/ui/tlx_pair_order.hpp"
#include "study/questionnaire/nasa_tlx.hpp"

namespace heritage::study::ui {

// Which part of the questionnaire is on screen.
enum class TlxPage {
  ratings,      // the six scales
  comparisons,  // one of the 15 pairs (comparison_index())
  review,       // all 15 chosen: Back or Submit
  finished,     // done; response() is valid
};

// The official text of one scale.
struct TlxScaleText {
  const char* title;       // "Mental Demand"
  const char* question;    // the one-line question of the NASA-TLX form
  const char* low_anchor;  // left end of the line ("Low"; "Good" for Performance)
  const char* high_anchor; // right end ("High"; "Poor" for Performance)
};
const TlxScaleText& tlx_scale_text(TlxDimension dimension);

// Where the controls of the page on screen were drawn in the last draw().
struct TlxLayout {
  std::array<UiRect, kTlxDimensions> scale_lines{};  // ratings: x0 = mark 0, x1 = mark 100
  UiRect continue_button;                             // ratings
  UiRect left_choice, right_choice;                   // comparisons
  UiRect back_button;                                 // comparisons, review
  UiRect submit_button;                               // review
};

class TlxScreen {
 public:
  // task_label: shown in the heading ("Glazing"). order_seed: see
  // tlx_order_seed(). weights_required: the protocol's nasa_tlx_weighted;
  // false skips the comparisons (raw TLX, response().weights empty).
  TlxScreen(std::string task_label, std::uint64_t order_seed, bool weights_required);

  // Draws the current page and handles this frame's mouse and keyboard input.
  // area: where to draw in ImGui screen coordinates; empty = the main viewport.
  ScreenResult draw(UiRect area = {});

  bool done() const { return page_ == TlxPage::finished; }
  TlxPage page() const { return page_; }
  // The validated response. A contract: only once done().
  const TlxResponse& response() const;

  // The rating the participant has set (0..100), or empty while untouched.
  std::optional<int> rating(TlxDimension dimension) const { return ratings_[static_cast<std::size_t>(dimension)]; }
  // The pair on screen now (comparisons page), 0..14.
  int comparison_index() const { return comparison_; }
  // The order and sides shown, and the choice made for each (presented order).
  const TlxPresentation& presentation() const { return presentation_; }
  const std::array<std::optional<TlxDimension>, 15>& choices() const { return choices_; }
  // The keyboard focus on the ratings page: 0..5 a scale, 6 the Continue button.
  int focused_scale() const { return focus_; }
  // The reason the last submission was refused (shown on screen), or empty.
  const std::string& message() const { return message_; }
  const TlxLayout& layout() const { return layout_; }

  // For the event log: {"order_seed", "weighted", "pairs": [{"position", "pair",
  // "left", "right", "chosen"}...] in presented order} (chosen null until
  // made; pairs empty for the raw TLX).
  nlohmann::json presentation_log() const;
  // The order, sides and choices for the questionnaire API (stored with the
  // response by study::Session::record_tlx). A contract: only once done();
  // empty for the raw TLX (no comparisons were shown).
  std::optional<TlxPresentationRecord> presentation_record() const;

 private:
  void draw_ratings();
  void draw_comparison();
  void draw_review();
  void submit_ratings();
  void choose(TlxDimension dimension);
  void submit();

  std::string task_label_;
  std::uint64_t order_seed_;
  bool weights_required_;
  TlxPresentation presentation_;
  std::array<std::optional<int>, kTlxDimensions> ratings_{};
  std::array<std::optional<TlxDimension>, 15> choices_{};
  TlxPage page_ = TlxPage::ratings;
  std::optional<TlxPage> drawn_page_;  // the page of the last draw(), to scroll a new page to its top
  int focus_ = 0;
  bool scroll_to_focus_ = false;
  int comparison_ = 0;
  std::string message_;
  TlxResponse response_;
  TlxLayout layout_;
};

}  // namespace heritage::study::ui
