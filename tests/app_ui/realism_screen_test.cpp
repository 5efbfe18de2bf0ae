// The realism Likert screen driven headless: keys 1-7, arrows, the mouse,
// nothing chosen at first, submission refused without a choice.
#include <gtest/gtest.h>

#include "study/app/ui/realism_screen.hpp"
#include "tests/app_ui/ui_driver.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study::ui {
namespace {

using testing::UiDriver;

class RealismScreenTest : public testing::HeritageTest {};

TEST_F(RealismScreenTest, DigitKeysChooseAndEnterSubmits) {
  RealismScreen s("Embroidery", realism_question("silk"));
  UiDriver ui([&] { s.draw(); });
  EXPECT_FALSE(s.rating().has_value());
  for (char c = '1'; c <= '7'; ++c) {
    ui.type(c);
    EXPECT_EQ(s.rating(), c - '0');
  }
  for (char c : {'8', '9', '0', 'a'}) {
    ui.type(c);
    EXPECT_EQ(s.rating(), 7) << "key " << c << " changed the choice";
  }
  ui.type('6');
  EXPECT_FALSE(s.done());
  ui.press(ImGuiKey_Enter);
  ASSERT_TRUE(s.done());
  EXPECT_EQ(s.rating(), 6);
  ui.type('2');  // a finished screen takes no more input
  EXPECT_EQ(s.rating(), 6);
}

TEST_F(RealismScreenTest, NothingChosenBlocksSubmission) {
  RealismScreen s("Glazing", realism_question("porcelain"));
  UiDriver ui([&] { s.draw(); });
  ui.press(ImGuiKey_Enter);
  EXPECT_FALSE(s.done());
  EXPECT_FALSE(s.message().empty());
  ui.frame();
  ui.click(s.layout().submit_button);
  EXPECT_FALSE(s.done());
  EXPECT_FALSE(s.rating().has_value());
  ui.press(ImGuiKey_RightArrow);  // first arrow: the middle
  EXPECT_EQ(s.rating(), 4);
  ui.press_n(ImGuiKey_RightArrow, 5);
  EXPECT_EQ(s.rating(), 7);
  ui.press_n(ImGuiKey_LeftArrow, 9);
  EXPECT_EQ(s.rating(), 1);
  ui.press(ImGuiKey_KeyPadEnter);
  ASSERT_TRUE(s.done());
  EXPECT_EQ(s.rating(), 1);
  EXPECT_TRUE(s.message().empty());
}

TEST_F(RealismScreenTest, MouseChoosesAndSubmits) {
  for (int want = 1; want <= 7; ++want) {
    RealismScreen s("Glazing", realism_question("porcelain"));
    UiDriver ui([&] { s.draw(); });
    ui.click(s.layout().options[static_cast<std::size_t>(want - 1)]);
    EXPECT_EQ(s.rating(), want);
    EXPECT_FALSE(s.done());
    ui.click(s.layout().submit_button);
    ASSERT_TRUE(s.done());
    EXPECT_EQ(s.rating(), want);
  }
}

TEST_F(RealismScreenTest, ShowsTheSeedsQuestionAndTheAnchors) {
  EXPECT_STREQ(realism_material_for(engine::TaskKind::glazing), "porcelain");
  EXPECT_STREQ(realism_material_for(engine::TaskKind::embroidery), "silk");
  RealismScreen s("Embroidery", realism_question(realism_material_for(engine::TaskKind::embroidery)));
  UiDriver ui([&] { s.draw(); });
  const std::string text = ui.frame_text();
  EXPECT_NE(text.find("How closely did the digital material resemble real silk?"), std::string::npos) << text;
  const std::size_t low = text.find("not at all");
  const std::size_t high = text.find("completely");
  ASSERT_NE(low, std::string::npos) << text;
  ASSERT_NE(high, std::string::npos) << text;
  EXPECT_LT(low, high);
  // Boxes 1..7 left to right, all the same size.
  for (std::size_t k = 1; k < 7; ++k) {
    EXPECT_LT(s.layout().options[k - 1].x1, s.layout().options[k].x0);
    EXPECT_FLOAT_EQ(s.layout().options[k].x1 - s.layout().options[k].x0, s.layout().options[0].x1 - s.layout().options[0].x0);
  }
}

}  // namespace
}  // namespace heritage::study::ui
