// The task-instructions screen of the session app: the task's name and the
// protocol's instruction text (study::Task::instructions), then either one
// "Start the task" button or, when the protocol has a practice trial
// (study::Task::practice_trial), a choice between "Practice trial first" and
// "Start the task" with neither pre-selected. Draws with Dear ImGui into the
// current frame (between ImGui::NewFrame and ImGui::Render); no GL calls, no
// session access: the app runs (and logs) the practice trial when choice()
// says so.
//
// Mouse: click a button. Keyboard: Left/Right or Tab choose a button, Enter
// presses it (with a single button Enter presses it directly).
#pragma once

#include <optional>
#include <string>

#include "study/app/ui/screen.hpp"

namespace heritage::study::ui {

enum class InstructionsChoice { start_task, practice_first };

struct InstructionsLayout {
  UiRect practice_button;  // empty when no practice is offered
  UiRect start_button;
};

class InstructionsScreen {
 public:
  // task_label: heading ("Glazing"); instructions: the protocol's text, shown
  // wrapped; offer_practice: show the practice choice.
  InstructionsScreen(std::string task_label, std::string instructions, bool offer_practice);

  // area: where to draw in ImGui screen coordinates; empty = the main viewport.
  ScreenResult draw(UiRect area = {});

  bool done() const { return choice_.has_value(); }
  // What the participant chose; empty until done().
  std::optional<InstructionsChoice> choice() const { return choice_; }
  // The keyboard-highlighted button, if any.
  std::optional<InstructionsChoice> highlighted() const { return highlight_; }
  const InstructionsLayout& layout() const { return layout_; }

 private:
  std::string task_label_;
  std::string instructions_;
  bool offer_practice_;
  std::optional<InstructionsChoice> highlight_;
  std::optional<InstructionsChoice> choice_;
  bool drawn_ = false;  // scrolled to the top on the first draw()
  InstructionsLayout layout_;
};

}  // namespace heritage::study::ui
