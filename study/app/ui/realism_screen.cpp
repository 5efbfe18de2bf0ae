#include "study/app/ui/realism_screen.hpp"

#include <imgui.h>

#include <algorithm>

#include "study/app/ui/imgui_input.hpp"
#include "study/app/ui/screen_parts.hpp"
#include "study/questionnaire/likert.hpp"

namespace heritage::study::ui {

std::string realism_question(std::string_view material) {
  return "How closely did the digital material resemble real " + std::string(material) + "?";
}

const char* realism_material_for(engine::TaskKind kind) {
  switch (kind) {
    case engine::TaskKind::glazing: return "porcelain";
    case engine::TaskKind::embroidery: return "silk";
  }
  return "material";  // unreachable: every TaskKind is named above
}

RealismScreen::RealismScreen(std::string task_label, std::string question)
    : task_label_(std::move(task_label)), question_(std::move(question)) {}

ScreenResult RealismScreen::draw(UiRect area) {
  layout_ = {};
  detail::begin_screen("##heritage_realism", area, !drawn_);
  drawn_ = true;
  const float em = ImGui::GetFontSize();
  detail::heading("Realism: " + task_label_);
  if (done_) {
    ImGui::TextUnformatted("Thank you. Your answer is recorded.");
    ImGui::End();
    return ScreenResult::done;
  }

  bool submit_now = false;
  if (const auto digit = detail::typed_digit(); digit && *digit >= kRealismMin && *digit <= kRealismMax) rating_ = *digit;
  if (detail::key_pressed(ImGuiKey_LeftArrow, true)) rating_ = rating_ ? std::max(kRealismMin, *rating_ - 1) : 4;
  if (detail::key_pressed(ImGuiKey_RightArrow, true)) rating_ = rating_ ? std::min(kRealismMax, *rating_ + 1) : 4;
  if (detail::enter_pressed()) submit_now = true;

  detail::wrapped(question_.c_str());
  ImGui::TextUnformatted("Choose one number: 1 = not at all realistic, 7 = completely realistic.");
  ImGui::Spacing();

  const float box = 3.5f * em;
  const float gap = 1.0f * em;
  const float row_x = ImGui::GetCursorScreenPos().x;
  for (int k = kRealismMin; k <= kRealismMax; ++k) {
    if (k > kRealismMin) ImGui::SameLine(0.0f, gap);
    const char label[2] = {static_cast<char>('0' + k), '\0'};
    ImGui::SetWindowFontScale(1.4f);
    if (detail::framed_button(label, ImVec2(box, box), rating_ == k)) rating_ = k;
    ImGui::SetWindowFontScale(1.0f);
    layout_.options[static_cast<std::size_t>(k - kRealismMin)] = detail::last_item_rect();
  }
  // The two verbal anchors under the end boxes.
  const float y = ImGui::GetCursorScreenPos().y;
  ImGui::SetCursorScreenPos(ImVec2(row_x, y));
  ImGui::TextUnformatted("not at all\nrealistic");
  const char* high = "completely\nrealistic";
  const float last_x1 = layout_.options.back().x1;
  ImGui::SetCursorScreenPos(ImVec2(last_x1 - ImGui::CalcTextSize(high).x, y));
  ImGui::TextUnformatted(high);
  ImGui::Spacing();

  detail::refusal(message_);
  if (ImGui::Button("Submit", ImVec2(8 * em, 2 * em))) submit_now = true;
  layout_.submit_button = detail::last_item_rect();
  ImGui::TextDisabled("Keyboard: type 1 to 7 or use Left/Right, then Enter.");
  ImGui::End();
  if (submit_now) submit();
  return done_ ? ScreenResult::done : ScreenResult::running;
}

void RealismScreen::submit() {
  if (!rating_) {
    message_ = "Please choose a number from 1 to 7 first.";
    return;
  }
  const common::Status valid = validate_realism(*rating_);
  if (!valid) {
    message_ = valid.error().reason;
    return;
  }
  message_.clear();
  done_ = true;
}

}  // namespace heritage::study::ui
