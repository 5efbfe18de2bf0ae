#include "study/app/ui/tlx_screen.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "common/check.hpp"
#include "study/app/ui/imgui_input.hpp"
#include "study/app/ui/screen_parts.hpp"

namespace heritage::study::ui {
namespace {

constexpr int kContinueFocus = kTlxDimensions;  // focus index of the Continue button
constexpr int kSteps = 20;                      // 0..100 in steps of 5
constexpr int kStep = 100 / kSteps;

// Titles and one-line questions of the NASA-TLX form; endpoints as in Hart &
// Staveland's rating-scale definitions (Performance runs Good -> Poor).
constexpr std::array<TlxScaleText, kTlxDimensions> kScaleText = {{
    {"Mental Demand", "How mentally demanding was the task?", "Low", "High"},
    {"Physical Demand", "How physically demanding was the task?", "Low", "High"},
    {"Temporal Demand", "How hurried or rushed was the pace of the task?", "Low", "High"},
    {"Performance", "How successful were you in accomplishing what you were asked to do?", "Good", "Poor"},
    {"Effort", "How hard did you have to work to accomplish your level of performance?", "Low", "High"},
    {"Frustration", "How insecure, discouraged, irritated, stressed, and annoyed were you?", "Low", "High"},
}};

const TlxScaleText& text_of(TlxDimension d) { return kScaleText[static_cast<std::size_t>(d)]; }

int rating_at(float x, float x0, float x1) {
  const float t = std::clamp((x - x0) / (x1 - x0), 0.0f, 1.0f);
  return static_cast<int>(std::lround(t * kSteps)) * kStep;
}

ImU32 color(ImGuiCol c) { return ImGui::GetColorU32(c); }

}  // namespace

const TlxScaleText& tlx_scale_text(TlxDimension dimension) { return text_of(dimension); }

TlxScreen::TlxScreen(std::string task_label, std::uint64_t order_seed, bool weights_required)
    : task_label_(std::move(task_label)),
      order_seed_(order_seed),
      weights_required_(weights_required),
      presentation_(tlx_presentation(order_seed)) {}

const TlxResponse& TlxScreen::response() const {
  CHECK(done());
  return response_;
}

ScreenResult TlxScreen::draw(UiRect area) {
  layout_ = {};
  detail::begin_screen("##heritage_nasa_tlx", area, drawn_page_ != page_);
  drawn_page_ = page_;
  switch (page_) {
    case TlxPage::ratings: draw_ratings(); break;
    case TlxPage::comparisons: draw_comparison(); break;
    case TlxPage::review: draw_review(); break;
    case TlxPage::finished:
      detail::heading("Workload questionnaire: " + task_label_);
      ImGui::TextUnformatted("Thank you. Your answers are recorded.");
      break;
  }
  ImGui::End();
  return done() ? ScreenResult::done : ScreenResult::running;
}

void TlxScreen::draw_ratings() {
  // Keyboard first, so this frame's drawing shows its effect.
  const bool shift = ImGui::GetIO().KeyShift;
  const int before = focus_;
  if (detail::key_pressed(ImGuiKey_UpArrow, true)) focus_ = std::max(0, focus_ - 1);
  if (detail::key_pressed(ImGuiKey_DownArrow, true)) focus_ = std::min(kContinueFocus, focus_ + 1);
  if (detail::key_pressed(ImGuiKey_Tab, true))
    focus_ = shift ? (focus_ + kContinueFocus) % (kContinueFocus + 1) : (focus_ + 1) % (kContinueFocus + 1);
  bool submit_now = false;
  if (focus_ < kContinueFocus) {
    auto& r = ratings_[static_cast<std::size_t>(focus_)];
    if (detail::key_pressed(ImGuiKey_LeftArrow, true)) r = r ? std::max(0, *r - kStep) : 50;
    if (detail::key_pressed(ImGuiKey_RightArrow, true)) r = r ? std::min(100, *r + kStep) : 50;
    if (detail::key_pressed(ImGuiKey_Home)) r = 0;
    if (detail::key_pressed(ImGuiKey_End)) r = 100;
  }
  if (detail::enter_pressed()) {
    if (focus_ < kContinueFocus)
      ++focus_;
    else
      submit_now = true;
  }
  if (focus_ != before) scroll_to_focus_ = true;

  detail::heading("Workload questionnaire (NASA-TLX): " + task_label_);
  detail::wrapped("Rate the task you just did on each of the six scales. Click on each line at the point that best "
          "matches your experience, between the two ends. Every scale needs a mark.");
  ImGui::Spacing();

  const float em = ImGui::GetFontSize();
  const ImGuiIO& io = ImGui::GetIO();
  for (int i = 0; i < kTlxDimensions; ++i) {
    const auto dim = static_cast<TlxDimension>(i);
    const TlxScaleText& text = text_of(dim);
    auto& r = ratings_[static_cast<std::size_t>(i)];
    ImGui::PushID(i);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 block_min = ImGui::GetCursorScreenPos();
    const float width = ImGui::GetContentRegionAvail().x;

    ImGui::TextUnformatted(text.title);
    if (!r) {
      ImGui::SameLine();
      ImGui::TextDisabled("(not rated yet)");
    }
    detail::wrapped(text.question);

    // The line: 21 marks, the ends and the middle taller, as on the paper form.
    const float half_step = 0.5f * (width - 4 * em) / kSteps;
    const float x0 = block_min.x + 2 * em;
    const float x1 = block_min.x + width - 2 * em;
    const float line_h = 2.0f * em;
    ImGui::SetCursorScreenPos(ImVec2(x0 - half_step, ImGui::GetCursorScreenPos().y));
    ImGui::InvisibleButton("line", ImVec2(x1 - x0 + 2 * half_step, line_h));
    const UiRect hit = detail::last_item_rect();
    if (ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      r = rating_at(io.MousePos.x, x0, x1);
      if (focus_ != i) focus_ = i;
    }
    const float y = hit.cy();
    layout_.scale_lines[static_cast<std::size_t>(i)] = {x0, hit.y0, x1, hit.y1};
    if (ImGui::IsItemHovered()) draw->AddRectFilled(ImVec2(hit.x0, hit.y0), ImVec2(hit.x1, hit.y1), color(ImGuiCol_FrameBgHovered));
    draw->AddLine(ImVec2(x0, y), ImVec2(x1, y), color(ImGuiCol_Text), 2.0f);
    for (int k = 0; k <= kSteps; ++k) {
      const float x = x0 + (x1 - x0) * static_cast<float>(k) / kSteps;
      const float h = (k % (kSteps / 2) == 0 ? 0.6f : 0.3f) * em;
      draw->AddLine(ImVec2(x, y - h), ImVec2(x, y), color(ImGuiCol_Text), 1.5f);
    }
    if (r) {
      const float x = x0 + (x1 - x0) * static_cast<float>(*r) / 100.0f;
      draw->AddRectFilled(ImVec2(x - 0.25f * em, y - 0.8f * em), ImVec2(x + 0.25f * em, y + 0.8f * em),
                          color(ImGuiCol_SliderGrabActive), 2.0f);
    }
    // Anchors under the two ends.
    ImGui::SetCursorScreenPos(ImVec2(x0 - 0.5f * ImGui::CalcTextSize(text.low_anchor).x, hit.y1));
    ImGui::TextUnformatted(text.low_anchor);
    ImGui::SameLine();
    ImGui::SetCursorScreenPos(ImVec2(x1 - 0.5f * ImGui::CalcTextSize(text.high_anchor).x, hit.y1));
    ImGui::TextUnformatted(text.high_anchor);

    const ImVec2 block_max(block_min.x + width, ImGui::GetItemRectMax().y + 0.25f * em);
    if (focus_ == i) {
      draw->AddRect(ImVec2(block_min.x - 0.25f * em, block_min.y - 0.25f * em), block_max, color(ImGuiCol_NavHighlight),
                    4.0f, 0, 3.0f);
      if (scroll_to_focus_) {
        ImGui::SetScrollHereY(0.5f);
        scroll_to_focus_ = false;
      }
    }
    ImGui::SetCursorScreenPos(ImVec2(block_min.x, block_max.y + 0.75f * em));
    ImGui::Dummy(ImVec2(0, 0));
    ImGui::PopID();
  }

  detail::refusal(message_);
  const char* label = weights_required_ ? "Continue" : "Submit";
  if (detail::framed_button(label, ImVec2(8 * em, 2 * em), focus_ == kContinueFocus)) {
    focus_ = kContinueFocus;
    submit_now = true;
  }
  layout_.continue_button = detail::last_item_rect();
  if (focus_ == kContinueFocus && scroll_to_focus_) {
    ImGui::SetScrollHereY(0.5f);
    scroll_to_focus_ = false;
  }
  ImGui::TextDisabled("Keyboard: Up/Down or Tab choose a scale, Left/Right move its mark, Home/End go to the ends, "
                      "Enter goes on.");
  if (submit_now) submit_ratings();
}

void TlxScreen::submit_ratings() {
  std::string missing;
  int first_missing = -1;
  for (int i = 0; i < kTlxDimensions; ++i) {
    if (ratings_[static_cast<std::size_t>(i)]) continue;
    if (first_missing < 0) first_missing = i;
    missing += std::string(missing.empty() ? "" : ", ") + kScaleText[static_cast<std::size_t>(i)].title;
  }
  if (first_missing >= 0) {
    message_ = "Please rate every scale before you go on. Not rated yet: " + missing + ".";
    focus_ = first_missing;
    scroll_to_focus_ = true;
    return;
  }
  message_.clear();
  for (std::size_t i = 0; i < ratings_.size(); ++i) response_.ratings[i] = *ratings_[i];
  if (weights_required_) {
    page_ = TlxPage::comparisons;
    comparison_ = 0;
  } else {
    submit();
  }
}

void TlxScreen::choose(TlxDimension dimension) {
  choices_[static_cast<std::size_t>(comparison_)] = dimension;
  if (comparison_ + 1 < static_cast<int>(choices_.size()))
    ++comparison_;
  else
    page_ = TlxPage::review;
}

void TlxScreen::draw_comparison() {
  const TlxPresentedPair& pair = presentation_[static_cast<std::size_t>(comparison_)];
  const auto& chosen = choices_[static_cast<std::size_t>(comparison_)];
  std::optional<TlxDimension> pick;
  bool back = detail::key_pressed(ImGuiKey_Backspace);
  if (detail::key_pressed(ImGuiKey_LeftArrow)) pick = pair.left;
  if (detail::key_pressed(ImGuiKey_RightArrow)) pick = pair.right;

  detail::heading("Workload questionnaire (NASA-TLX): " + task_label_);
  ImGui::Text("Comparison %d of %d", comparison_ + 1, static_cast<int>(presentation_.size()));
  detail::wrapped("Which of the two was the more important source of workload in the task you just did? Choose one.");
  ImGui::Spacing();

  const float em = ImGui::GetFontSize();
  const float spacing = 2 * em;
  const float column = 0.5f * (ImGui::GetContentRegionAvail().x - spacing);
  ImGui::PushID(comparison_);
  const std::array<TlxDimension, 2> sides = {pair.left, pair.right};
  for (std::size_t s = 0; s < sides.size(); ++s) {
    const TlxScaleText& text = text_of(sides[s]);
    if (s == 1) ImGui::SameLine(0.0f, spacing);
    ImGui::BeginGroup();
    ImGui::PushID(static_cast<int>(s));
    ImGui::SetWindowFontScale(1.2f);
    if (detail::framed_button(text.title, ImVec2(column, 4 * em), chosen == sides[s])) pick = sides[s];
    ImGui::SetWindowFontScale(1.0f);
    (s == 0 ? layout_.left_choice : layout_.right_choice) = detail::last_item_rect();
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + column);
    ImGui::TextUnformatted(text.question);
    ImGui::PopTextWrapPos();
    ImGui::PopID();
    ImGui::EndGroup();
  }
  ImGui::PopID();
  ImGui::Spacing();
  if (ImGui::Button("Back", ImVec2(8 * em, 2 * em))) back = true;
  layout_.back_button = detail::last_item_rect();
  ImGui::TextDisabled("Keyboard: Left or Right chooses that side, Backspace goes back.");

  if (pick) {
    choose(*pick);
  } else if (back) {
    if (comparison_ > 0)
      --comparison_;
    else
      page_ = TlxPage::ratings;
  }
}

void TlxScreen::draw_review() {
  bool back = detail::key_pressed(ImGuiKey_Backspace);
  bool submit_now = detail::enter_pressed();
  detail::heading("Workload questionnaire (NASA-TLX): " + task_label_);
  detail::wrapped("You have made all 15 comparisons. Submit to finish, or go back to change your last choices.");
  ImGui::Spacing();
  detail::refusal(message_);
  const float em = ImGui::GetFontSize();
  if (ImGui::Button("Back", ImVec2(8 * em, 2 * em))) back = true;
  layout_.back_button = detail::last_item_rect();
  ImGui::SameLine(0.0f, 2 * em);
  if (detail::framed_button("Submit", ImVec2(8 * em, 2 * em), true)) submit_now = true;
  layout_.submit_button = detail::last_item_rect();
  ImGui::TextDisabled("Keyboard: Enter submits, Backspace goes back.");
  if (submit_now) {
    submit();
  } else if (back) {
    page_ = TlxPage::comparisons;
    comparison_ = static_cast<int>(presentation_.size()) - 1;
  }
}

void TlxScreen::submit() {
  response_.weights.reset();
  if (weights_required_) {
    std::array<TlxDimension, 15> canonical{};
    for (std::size_t k = 0; k < presentation_.size(); ++k) {
      CHECK(choices_[k].has_value());  // the review page is reached only after all 15
      canonical[static_cast<std::size_t>(presentation_[k].pair_index)] = *choices_[k];
    }
    const auto weights = tlx_weights_from_choices(canonical);
    if (!weights) {
      message_ = weights.error().reason;
      return;
    }
    response_.weights = weights.value();
  }
  const common::Status valid = validate_tlx(response_, weights_required_);
  if (!valid) {
    message_ = valid.error().reason;
    return;
  }
  message_.clear();
  page_ = TlxPage::finished;
}

std::optional<TlxPresentationRecord> TlxScreen::presentation_record() const {
  CHECK(done());
  if (!weights_required_) return std::nullopt;
  TlxPresentationRecord r;
  r.order_seed = order_seed_;
  r.pairs = presentation_;
  for (std::size_t k = 0; k < presentation_.size(); ++k) {
    CHECK(choices_[k].has_value());
    r.chosen[k] = *choices_[k];
  }
  return r;
}

nlohmann::json TlxScreen::presentation_log() const {
  nlohmann::json pairs = nlohmann::json::array();
  for (std::size_t k = 0; weights_required_ && k < presentation_.size(); ++k) {
    const auto& p = presentation_[k];
    const auto& c = choices_[k];
    pairs.push_back({{"position", k + 1},
                     {"pair", p.pair_index},
                     {"left", kTlxNames[static_cast<std::size_t>(p.left)]},
                     {"right", kTlxNames[static_cast<std::size_t>(p.right)]},
                     {"chosen", c ? nlohmann::json(kTlxNames[static_cast<std::size_t>(*c)]) : nlohmann::json(nullptr)}});
  }
  return {{"order_seed", order_seed_}, {"weighted", weights_required_}, {"pairs", std::move(pairs)}};
}

}  // namespace heritage::study::ui
