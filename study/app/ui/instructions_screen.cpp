#include "study/app/ui/instructions_screen.hpp"

#include <imgui.h>

#include "study/app/ui/imgui_input.hpp"
#include "study/app/ui/screen_parts.hpp"

namespace heritage::study::ui {

InstructionsScreen::InstructionsScreen(std::string task_label, std::string instructions, bool offer_practice)
    : task_label_(std::move(task_label)), instructions_(std::move(instructions)), offer_practice_(offer_practice) {}

ScreenResult InstructionsScreen::draw(UiRect area) {
  layout_ = {};
  detail::begin_screen("##heritage_instructions", area, !drawn_);
  drawn_ = true;
  const float em = ImGui::GetFontSize();
  detail::heading("Task: " + task_label_);
  detail::wrapped(instructions_.c_str());
  ImGui::Spacing();
  ImGui::Spacing();

  std::optional<InstructionsChoice> pressed;
  if (!done()) {
    if (offer_practice_) {
      // Practice is on the left, the task on the right.
      if (detail::key_pressed(ImGuiKey_LeftArrow)) highlight_ = InstructionsChoice::practice_first;
      if (detail::key_pressed(ImGuiKey_RightArrow)) highlight_ = InstructionsChoice::start_task;
      if (detail::key_pressed(ImGuiKey_Tab))
        highlight_ = highlight_ == InstructionsChoice::practice_first ? InstructionsChoice::start_task
                                                                      : InstructionsChoice::practice_first;
      if (detail::enter_pressed() && highlight_) pressed = highlight_;
    } else if (detail::enter_pressed()) {
      pressed = InstructionsChoice::start_task;
    }
  }

  const ImVec2 size(12 * em, 2.5f * em);
  if (offer_practice_) {
    ImGui::TextUnformatted("You may do one practice trial first. It is not scored.");
    if (detail::framed_button("Practice trial first", size, highlight_ == InstructionsChoice::practice_first))
      pressed = InstructionsChoice::practice_first;
    layout_.practice_button = detail::last_item_rect();
    ImGui::SameLine(0.0f, 2 * em);
  }
  if (detail::framed_button("Start the task", size, highlight_ == InstructionsChoice::start_task || !offer_practice_))
    pressed = InstructionsChoice::start_task;
  layout_.start_button = detail::last_item_rect();
  ImGui::TextDisabled(offer_practice_ ? "Keyboard: Left/Right or Tab choose, Enter confirms." : "Keyboard: Enter starts.");
  ImGui::End();
  if (pressed && !done()) choice_ = pressed;
  return done() ? ScreenResult::done : ScreenResult::running;
}

}  // namespace heritage::study::ui
