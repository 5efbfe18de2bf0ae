// The task-instructions screen driven headless: the protocol's text is what
// is shown, the practice choice has no default, and both the keyboard and
// the mouse make it.
#include <gtest/gtest.h>

#include "study/app/ui/instructions_screen.hpp"
#include "study/protocol/loader.hpp"
#include "tests/app_ui/ui_driver.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study::ui {
namespace {

using testing::UiDriver;

class InstructionsScreenTest : public testing::HeritageTest {};

TEST_F(InstructionsScreenTest, ShowsTheProtocolsInstructionText) {
  const auto protocol = load_protocol(testing::source_dir() / "protocols" / "pilot-small.json");
  ASSERT_TRUE(protocol.ok()) << protocol.error().message();
  for (const Task& task : protocol.value().tasks) {
    ASSERT_FALSE(task.instructions.empty()) << task.id;
    InstructionsScreen s(task.id, task.instructions, task.practice_trial);
    UiDriver ui([&] { s.draw(); });
    const std::string text = ui.frame_text();
    // Wrapped text is logged line by line; compare with line breaks as spaces.
    std::string flat = text;
    for (char& c : flat)
      if (c == '\n') c = ' ';
    std::string words;
    for (const char c : flat) {
      if (c == ' ' && !words.empty() && words.back() == ' ') continue;
      words += c;
    }
    EXPECT_NE(words.find(task.instructions), std::string::npos) << text;
    EXPECT_NE(text.find("Task: " + task.id), std::string::npos) << text;
  }
}

TEST_F(InstructionsScreenTest, WithoutPracticeEnterStarts) {
  InstructionsScreen s("Glazing", "Glaze the vase evenly.", false);
  UiDriver ui([&] { s.draw(); });
  EXPECT_TRUE(s.layout().practice_button.empty());
  EXPECT_FALSE(s.layout().start_button.empty());
  EXPECT_EQ(ui.frame_text().find("Practice"), std::string::npos);
  EXPECT_FALSE(s.done());
  ui.press(ImGuiKey_Enter);
  ASSERT_TRUE(s.done());
  EXPECT_EQ(s.choice(), InstructionsChoice::start_task);
}

TEST_F(InstructionsScreenTest, PracticeChoiceHasNoDefaultAndWorksByKeyboard) {
  InstructionsScreen s("Embroidery", "Make a satin stitch.", true);
  UiDriver ui([&] { s.draw(); });
  ASSERT_FALSE(s.layout().practice_button.empty());
  EXPECT_LT(s.layout().practice_button.x1, s.layout().start_button.x0);
  ui.press(ImGuiKey_Enter);  // nothing highlighted: Enter does nothing
  EXPECT_FALSE(s.done());
  ui.press(ImGuiKey_RightArrow);
  EXPECT_EQ(s.highlighted(), InstructionsChoice::start_task);
  ui.press(ImGuiKey_Tab);
  EXPECT_EQ(s.highlighted(), InstructionsChoice::practice_first);
  ui.press(ImGuiKey_Tab);
  ui.press(ImGuiKey_LeftArrow);
  EXPECT_EQ(s.highlighted(), InstructionsChoice::practice_first);
  EXPECT_FALSE(s.done());
  ui.press(ImGuiKey_Enter);
  ASSERT_TRUE(s.done());
  EXPECT_EQ(s.choice(), InstructionsChoice::practice_first);
  ui.press(ImGuiKey_RightArrow);
  ui.press(ImGuiKey_Enter);
  EXPECT_EQ(s.choice(), InstructionsChoice::practice_first);  // final once made
}

TEST_F(InstructionsScreenTest, PracticeChoiceByMouse) {
  for (const auto want : {InstructionsChoice::practice_first, InstructionsChoice::start_task}) {
    InstructionsScreen s("Embroidery", "Make a satin stitch.", true);
    UiDriver ui([&] { s.draw(); });
    ui.click(want == InstructionsChoice::practice_first ? s.layout().practice_button : s.layout().start_button);
    ASSERT_TRUE(s.done());
    EXPECT_EQ(s.choice(), want);
  }
}

}  // namespace
}  // namespace heritage::study::ui
