// The 7-point material-realism item as the participant sees it in the session
// app: the seed's question, seven boxes 1..7 (1 = not at all realistic,
// 7 = completely realistic), none chosen at first, and a Submit button. It
// reports done only with a rating study::validate_realism accepted. Draws
// with Dear ImGui into the current frame (between ImGui::NewFrame and
// ImGui::Render); no GL calls, no session or database access: the app
// records rating() through study::Session::record_realism.
//
// Mouse: click a box, then Submit. Keyboard: type 1-7, or Left/Right (the
// first press on no choice picks 4), then Enter.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "engine/scene/scene.hpp"
#include "study/app/ui/screen.hpp"

namespace heritage::study::ui {

// The seed's wording: "How closely did the digital material resemble real
// <material>?" with material e.g. "porcelain" or "silk".
std::string realism_question(std::string_view material);
// The material the seed names for a task of this kind: glazing -> "porcelain",
// embroidery -> "silk".
const char* realism_material_for(engine::TaskKind kind);

struct RealismLayout {
  std::array<UiRect, 7> options{};  // [k] = the box of rating k + 1
  UiRect submit_button;
};

class RealismScreen {
 public:
  // task_label: shown in the heading. question: e.g. realism_question("silk").
  RealismScreen(std::string task_label, std::string question);

  // area: where to draw in ImGui screen coordinates; empty = the main viewport.
  ScreenResult draw(UiRect area = {});

  bool done() const { return done_; }
  // The chosen rating 1..7, or empty before any choice. Final once done().
  std::optional<int> rating() const { return rating_; }
  const std::string& message() const { return message_; }
  const RealismLayout& layout() const { return layout_; }

 private:
  void submit();

  std::string task_label_;
  std::string question_;
  std::optional<int> rating_;
  bool done_ = false;
  bool drawn_ = false;  // scrolled to the top on the first draw()
  std::string message_;
  RealismLayout layout_;
};

}  // namespace heritage::study::ui
