// The NASA-TLX screen driven headless, frame by frame, with a real ImGui
// context: completed with the keyboard alone and with the mouse alone, the
// response and weights it reports, untouched scales blocking submission,
// going back, the raw (unweighted) variant, and the text on screen.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "study/app/ui/tlx_screen.hpp"
#include "tests/app_ui/ui_driver.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study::ui {
namespace {

using testing::UiDriver;
using Ratings = std::array<int, kTlxDimensions>;
// rank[d]: 0 = the participant's most important source of workload. Choosing
// by a strict ranking makes the weights 5 - rank.
using Ranking = std::array<int, kTlxDimensions>;

std::size_t idx(TlxDimension d) { return static_cast<std::size_t>(d); }

std::array<int, kTlxDimensions> weights_of(const Ranking& rank) {
  std::array<int, kTlxDimensions> w{};
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 5 - rank[i];
  return w;
}

class TlxScreenTest : public testing::HeritageTest {
 protected:
  // Rates every scale with Left/Right alone, Enter after each; ends on Continue.
  static void rate_by_keys(UiDriver& ui, const TlxScreen& s, const Ratings& target) {
    for (int i = 0; i < kTlxDimensions; ++i) {
      ASSERT_EQ(s.focused_scale(), i);
      ASSERT_FALSE(s.rating(static_cast<TlxDimension>(i)).has_value()) << "scale " << i << " had a mark before any input";
      ui.press(ImGuiKey_RightArrow);  // the first press places the mark at 50
      ASSERT_EQ(s.rating(static_cast<TlxDimension>(i)), 50);
      const int steps = (target[static_cast<std::size_t>(i)] - 50) / 5;
      ui.press_n(steps > 0 ? ImGuiKey_RightArrow : ImGuiKey_LeftArrow, std::abs(steps));
      ASSERT_EQ(s.rating(static_cast<TlxDimension>(i)), target[static_cast<std::size_t>(i)]);
      ui.press(ImGuiKey_Enter);
    }
  }
  static void compare_by_keys(UiDriver& ui, const TlxScreen& s, const Ranking& rank) {
    for (int k = 0; k < 15; ++k) {
      ASSERT_EQ(s.page(), TlxPage::comparisons);
      ASSERT_EQ(s.comparison_index(), k);
      const TlxPresentedPair& p = s.presentation()[static_cast<std::size_t>(k)];
      ui.press(rank[idx(p.left)] < rank[idx(p.right)] ? ImGuiKey_LeftArrow : ImGuiKey_RightArrow);
    }
  }
  static void compare_by_mouse(UiDriver& ui, const TlxScreen& s, const Ranking& rank) {
    for (int k = 0; k < 15; ++k) {
      ui.frame();  // the layout of the pair now on screen
      ASSERT_EQ(s.page(), TlxPage::comparisons);
      ASSERT_EQ(s.comparison_index(), k);
      const TlxPresentedPair& p = s.presentation()[static_cast<std::size_t>(k)];
      const bool left = rank[idx(p.left)] < rank[idx(p.right)];
      const UiRect target = left ? s.layout().left_choice : s.layout().right_choice;
      ASSERT_FALSE(target.empty());
      ui.click(target);
      ASSERT_EQ(s.choices()[static_cast<std::size_t>(k)], left ? p.left : p.right);
    }
  }
  // The x of mark `value` on scale i's line.
  static float mark_x(const TlxScreen& s, int i, int value) {
    const UiRect& line = s.layout().scale_lines[static_cast<std::size_t>(i)];
    return line.x0 + (line.x1 - line.x0) * static_cast<float>(value) / 100.0f;
  }
};

TEST_F(TlxScreenTest, KeyboardOnlyCompletesTheWeightedTlx) {
  TlxScreen s("Embroidery", tlx_order_seed(20261212, "P007", "embroidery"), true);
  UiDriver ui([&] { s.draw(); });
  const Ratings target = {35, 80, 50, 100, 0, 65};
  rate_by_keys(ui, s, target);
  ASSERT_EQ(s.focused_scale(), kTlxDimensions);  // on Continue
  EXPECT_EQ(s.page(), TlxPage::ratings);
  ui.press(ImGuiKey_Enter);
  ASSERT_EQ(s.page(), TlxPage::comparisons);
  const Ranking rank = {2, 5, 3, 1, 0, 4};
  compare_by_keys(ui, s, rank);
  ASSERT_EQ(s.page(), TlxPage::review);
  EXPECT_FALSE(s.done());
  ui.press(ImGuiKey_Enter);
  ASSERT_TRUE(s.done());
  const TlxResponse& r = s.response();
  for (std::size_t i = 0; i < r.ratings.size(); ++i) EXPECT_EQ(r.ratings[i], target[i]) << kTlxNames[i];
  ASSERT_TRUE(r.weights.has_value());
  EXPECT_EQ(*r.weights, weights_of(rank));
  EXPECT_TRUE(validate_tlx(r, true).ok());
  // The log entry names what was shown and chosen, in presented order.
  const auto log = s.presentation_log();
  ASSERT_EQ(log["pairs"].size(), 15u);
  for (std::size_t k = 0; k < 15; ++k) {
    const auto& p = s.presentation()[k];
    EXPECT_EQ(log["pairs"][k]["left"], kTlxNames[idx(p.left)]);
    EXPECT_EQ(log["pairs"][k]["right"], kTlxNames[idx(p.right)]);
    const TlxDimension winner = rank[idx(p.left)] < rank[idx(p.right)] ? p.left : p.right;
    EXPECT_EQ(log["pairs"][k]["chosen"], kTlxNames[idx(winner)]);
  }
  EXPECT_EQ(log["order_seed"].get<std::uint64_t>(), tlx_order_seed(20261212, "P007", "embroidery"));
  // The record for the questionnaire API says the same and passes its validation.
  const auto record = s.presentation_record();
  ASSERT_TRUE(record.has_value());
  EXPECT_EQ(record->order_seed, tlx_order_seed(20261212, "P007", "embroidery"));
  for (std::size_t k = 0; k < 15; ++k) {
    const auto& p = s.presentation()[k];
    EXPECT_EQ(record->pairs[k].pair_index, p.pair_index);
    EXPECT_EQ(record->pairs[k].left, p.left);
    EXPECT_EQ(record->pairs[k].right, p.right);
    EXPECT_EQ(record->chosen[k], rank[idx(p.left)] < rank[idx(p.right)] ? p.left : p.right);
  }
  EXPECT_TRUE(validate_tlx_presentation(*record, r).ok());
}

TEST_F(TlxScreenTest, MouseOnlyCompletesTheWeightedTlx) {
  TlxScreen s("Glazing", 99, true);
  UiDriver ui([&] { s.draw(); });
  const Ratings target = {5, 95, 20, 45, 70, 100};
  for (int i = 0; i < kTlxDimensions; ++i) {
    const UiRect line = s.layout().scale_lines[static_cast<std::size_t>(i)];
    ASSERT_FALSE(line.empty());
    ui.click(mark_x(s, i, target[static_cast<std::size_t>(i)]), line.cy());
    EXPECT_EQ(s.rating(static_cast<TlxDimension>(i)), target[static_cast<std::size_t>(i)]) << "scale " << i;
  }
  // A drag moves the mark with the mouse; a click a little off a mark snaps to the nearest.
  ui.drag(mark_x(s, 2, 20), mark_x(s, 2, 60), s.layout().scale_lines[2].cy());
  EXPECT_EQ(s.rating(TlxDimension::temporal), 60);
  const float step_px = mark_x(s, 0, 5) - mark_x(s, 0, 0);
  ui.click(mark_x(s, 0, 5) + 0.4f * step_px, s.layout().scale_lines[0].cy());
  EXPECT_EQ(s.rating(TlxDimension::mental), 5);
  ui.click(mark_x(s, 0, 5) + 0.6f * step_px, s.layout().scale_lines[0].cy());
  EXPECT_EQ(s.rating(TlxDimension::mental), 10);
  ui.click(mark_x(s, 0, 0) - 0.4f * step_px, s.layout().scale_lines[0].cy());  // beyond the left end
  EXPECT_EQ(s.rating(TlxDimension::mental), 0);
  ui.click(s.layout().continue_button);
  ASSERT_EQ(s.page(), TlxPage::comparisons);
  const Ranking rank = {0, 1, 2, 3, 4, 5};
  compare_by_mouse(ui, s, rank);
  ASSERT_EQ(s.page(), TlxPage::review);
  ui.frame();
  ui.click(s.layout().submit_button);
  ASSERT_TRUE(s.done());
  const Ratings expected = {0, 95, 60, 45, 70, 100};
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(s.response().ratings[i], expected[i]) << kTlxNames[i];
  EXPECT_EQ(*s.response().weights, weights_of(rank));
}

TEST_F(TlxScreenTest, UntouchedScalesBlockSubmission) {
  TlxScreen s("Glazing", 5, true);
  UiDriver ui([&] { s.draw(); });
  ui.click(s.layout().continue_button);  // nothing rated
  EXPECT_EQ(s.page(), TlxPage::ratings);
  EXPECT_NE(s.message().find("Mental Demand"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("Frustration"), std::string::npos) << s.message();
  EXPECT_EQ(s.focused_scale(), 0);  // sent to the first unrated scale
  // Rate all but Effort by keyboard (Enter skips over it).
  for (int i = 0; i < kTlxDimensions; ++i) {
    if (i != static_cast<int>(TlxDimension::effort)) ui.press(ImGuiKey_End);
    ui.press(ImGuiKey_Enter);
  }
  EXPECT_FALSE(s.rating(TlxDimension::effort).has_value());
  ui.press(ImGuiKey_Enter);  // on Continue
  EXPECT_EQ(s.page(), TlxPage::ratings);
  EXPECT_FALSE(s.done());
  EXPECT_EQ(s.message().find("Mental"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("Effort"), std::string::npos) << s.message();
  EXPECT_EQ(s.focused_scale(), static_cast<int>(TlxDimension::effort));
  EXPECT_NE(ui.frame_text().find("Not rated yet: Effort."), std::string::npos);
  ui.press(ImGuiKey_Home);  // 0 is a rating like any other
  EXPECT_EQ(s.rating(TlxDimension::effort), 0);
  ui.press(ImGuiKey_Tab);
  ui.press(ImGuiKey_Tab);
  ASSERT_EQ(s.focused_scale(), kTlxDimensions);
  ui.press(ImGuiKey_Enter);
  EXPECT_EQ(s.page(), TlxPage::comparisons);
  EXPECT_TRUE(s.message().empty());
}

TEST_F(TlxScreenTest, FocusMovesWithArrowsAndTabBothWays) {
  TlxScreen s("Glazing", 5, true);
  UiDriver ui([&] { s.draw(); });
  ui.press_n(ImGuiKey_DownArrow, 3);
  EXPECT_EQ(s.focused_scale(), 3);
  ui.press(ImGuiKey_UpArrow);
  EXPECT_EQ(s.focused_scale(), 2);
  ui.press(ImGuiKey_Tab, /*shift=*/true);
  EXPECT_EQ(s.focused_scale(), 1);
  ui.press(ImGuiKey_Tab, true);
  ui.press(ImGuiKey_Tab, true);
  EXPECT_EQ(s.focused_scale(), kTlxDimensions);  // wraps to Continue
  ui.press(ImGuiKey_Tab);
  EXPECT_EQ(s.focused_scale(), 0);
  ui.press_n(ImGuiKey_UpArrow, 2);
  EXPECT_EQ(s.focused_scale(), 0);  // arrows stop at the ends
  // Marks clamp at the ends and move by 5.
  ui.press(ImGuiKey_LeftArrow);
  ui.press_n(ImGuiKey_LeftArrow, 12);
  EXPECT_EQ(s.rating(TlxDimension::mental), 0);
  ui.press_n(ImGuiKey_RightArrow, 25);
  EXPECT_EQ(s.rating(TlxDimension::mental), 100);
  for (int i = 1; i < kTlxDimensions; ++i) EXPECT_FALSE(s.rating(static_cast<TlxDimension>(i)).has_value());
}

TEST_F(TlxScreenTest, KeyboardFocusScrollsTheScaleIntoViewOnASmallDisplay) {
  TlxScreen s("Glazing", 5, true);
  constexpr float kHeight = 300;
  UiDriver ui([&] { s.draw(); }, 900, kHeight);
  const UiRect last_before = s.layout().scale_lines[5];
  EXPECT_GT(last_before.y1, kHeight);  // off screen at first: the test needs a display that is too small
  ui.press_n(ImGuiKey_DownArrow, 5);
  ui.frame();
  const UiRect last = s.layout().scale_lines[5];
  EXPECT_GE(last.y0, 0.0f);
  EXPECT_LE(last.y1, kHeight);
  ui.press(ImGuiKey_RightArrow);
  ui.frame();
  ui.click(mark_x(s, 5, 25), s.layout().scale_lines[5].cy());  // and the mouse hits what is shown
  EXPECT_EQ(s.rating(TlxDimension::frustration), 25);
}

TEST_F(TlxScreenTest, DrawsInsideTheAreaTheAppGives) {
  TlxScreen s("Glazing", 5, false);
  const UiRect area{200, 40, 900, 760};
  UiDriver ui([&] { s.draw(area); });
  for (const UiRect& line : s.layout().scale_lines) {
    EXPECT_GT(line.x0, area.x0);
    EXPECT_LT(line.x1, area.x1);
    EXPECT_GT(line.y0, area.y0);
    EXPECT_LT(line.y1, area.y1);
  }
  ui.click(mark_x(s, 1, 30), s.layout().scale_lines[1].cy());
  EXPECT_EQ(s.rating(TlxDimension::physical), 30);
  ui.click(10, s.layout().scale_lines[0].cy());  // left of the area: not the screen's
  EXPECT_FALSE(s.rating(TlxDimension::mental).has_value());
}

TEST_F(TlxScreenTest, BackspaceRevisesAnEarlierChoiceAndTheRatings) {
  TlxScreen s("Glazing", 1234, true);
  UiDriver ui([&] { s.draw(); });
  rate_by_keys(ui, s, {50, 50, 50, 50, 50, 50});
  ui.press(ImGuiKey_Enter);
  ASSERT_EQ(s.page(), TlxPage::comparisons);
  ui.press(ImGuiKey_Backspace);  // back to the ratings, which are kept
  ASSERT_EQ(s.page(), TlxPage::ratings);
  EXPECT_EQ(s.rating(TlxDimension::effort), 50);
  ui.press(ImGuiKey_Enter);
  ASSERT_EQ(s.page(), TlxPage::comparisons);
  // Always-left for three pairs, then back twice and change pair 2 to right.
  ui.press_n(ImGuiKey_LeftArrow, 3);
  ASSERT_EQ(s.comparison_index(), 3);
  ui.press_n(ImGuiKey_Backspace, 2);
  ASSERT_EQ(s.comparison_index(), 1);
  EXPECT_EQ(s.choices()[1], s.presentation()[1].left);  // still shown as chosen
  ui.frame();
  ui.click(s.layout().back_button);
  ASSERT_EQ(s.comparison_index(), 0);
  ui.press(ImGuiKey_LeftArrow);
  ui.press(ImGuiKey_RightArrow);
  EXPECT_EQ(s.choices()[1], s.presentation()[1].right);
  EXPECT_EQ(s.comparison_index(), 2);
  // Finish with a ranking, come back from the review page, change the last choice.
  const Ranking rank = {5, 4, 3, 2, 1, 0};
  for (int k = 2; k < 15; ++k) {
    const auto& p = s.presentation()[static_cast<std::size_t>(k)];
    ui.press(rank[idx(p.left)] < rank[idx(p.right)] ? ImGuiKey_LeftArrow : ImGuiKey_RightArrow);
  }
  ASSERT_EQ(s.page(), TlxPage::review);
  ui.press(ImGuiKey_Backspace);
  ASSERT_EQ(s.page(), TlxPage::comparisons);
  ASSERT_EQ(s.comparison_index(), 14);
  const auto& last = s.presentation()[14];
  ui.press(rank[idx(last.left)] < rank[idx(last.right)] ? ImGuiKey_LeftArrow : ImGuiKey_RightArrow);
  ui.press(ImGuiKey_Enter);
  ASSERT_TRUE(s.done());
  // Pairs 0 and 1 were answered "left" and "right" regardless of the ranking.
  std::array<int, kTlxDimensions> expected{};
  for (std::size_t k = 0; k < 15; ++k) {
    const auto& p = s.presentation()[k];
    const TlxDimension winner = k == 0 ? p.left : k == 1 ? p.right : (rank[idx(p.left)] < rank[idx(p.right)] ? p.left : p.right);
    ++expected[idx(winner)];
  }
  EXPECT_EQ(*s.response().weights, expected);
}

TEST_F(TlxScreenTest, RawTlxSkipsTheComparisons) {
  TlxScreen s("Glazing", 3, false);
  UiDriver ui([&] { s.draw(); });
  rate_by_keys(ui, s, {10, 20, 30, 40, 50, 60});
  ui.press(ImGuiKey_Enter);
  ASSERT_TRUE(s.done());
  EXPECT_FALSE(s.response().weights.has_value());
  EXPECT_TRUE(validate_tlx(s.response(), false).ok());
  EXPECT_EQ(s.response().ratings[5], 60);
  EXPECT_TRUE(s.presentation_log()["pairs"].empty());
  EXPECT_FALSE(s.presentation_record().has_value());
}

TEST_F(TlxScreenTest, ShowsTheOfficialScalesAnchorsAndThePairOnScreen) {
  TlxScreen s("Glazing", 77, true);
  UiDriver ui([&] { s.draw(); });
  const std::string text = ui.frame_text();
  std::size_t at = 0;
  for (int i = 0; i < kTlxDimensions; ++i) {
    const TlxScaleText& t = tlx_scale_text(static_cast<TlxDimension>(i));
    // In order: title, question, left anchor, right anchor.
    for (const char* piece : {t.title, t.question, t.low_anchor, t.high_anchor}) {
      const std::size_t found = text.find(piece, at);
      ASSERT_NE(found, std::string::npos) << piece << " after offset " << at << " in:\n" << text;
      at = found + std::string(piece).size();
    }
  }
  EXPECT_STREQ(tlx_scale_text(TlxDimension::performance).low_anchor, "Good");
  EXPECT_STREQ(tlx_scale_text(TlxDimension::performance).high_anchor, "Poor");
  EXPECT_STREQ(tlx_scale_text(TlxDimension::mental).low_anchor, "Low");
  EXPECT_EQ(text.find("Comparison"), std::string::npos);
  rate_by_keys(ui, s, {50, 50, 50, 50, 50, 50});
  ui.press(ImGuiKey_Enter);
  const std::string pair_text = ui.frame_text();
  const auto& p = s.presentation()[0];
  const std::size_t left = pair_text.find(tlx_scale_text(p.left).title);
  const std::size_t right = pair_text.find(tlx_scale_text(p.right).title);
  ASSERT_NE(left, std::string::npos) << pair_text;
  ASSERT_NE(right, std::string::npos) << pair_text;
  EXPECT_LT(left, right);
  EXPECT_LT(s.layout().left_choice.x1, s.layout().right_choice.x0);  // left is left
  EXPECT_NE(pair_text.find("Comparison 1 of 15"), std::string::npos);
}

TEST_F(TlxScreenTest, TheScreenShowsThePresentationItReports) {
  // Two seeds: the first pair's left title on screen is the reported one, and they differ.
  int differing = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    TlxScreen a("Glazing", seed, true), b("Glazing", seed + 100, true);
    for (TlxScreen* s : {&a, &b}) {
      UiDriver ui([&] { s->draw(); });
      rate_by_keys(ui, *s, {50, 50, 50, 50, 50, 50});
      ui.press(ImGuiKey_Enter);
      ASSERT_EQ(s->page(), TlxPage::comparisons);
      for (int k = 0; k < 15; ++k) {
        const auto& p = s->presentation()[static_cast<std::size_t>(k)];
        const std::string text = ui.frame_text();
        ASSERT_LT(text.find(tlx_scale_text(p.left).title), text.find(tlx_scale_text(p.right).title));
        ui.press(ImGuiKey_LeftArrow);
      }
    }
    const auto& pa = a.presentation();
    const auto& pb = b.presentation();
    for (std::size_t k = 0; k < 15; ++k)
      if (pa[k].pair_index != pb[k].pair_index || pa[k].left != pb[k].left) ++differing;
    EXPECT_EQ(a.presentation()[0].pair_index, tlx_presentation(seed)[0].pair_index);
  }
  EXPECT_GT(differing, 0);
}

}  // namespace
}  // namespace heritage::study::ui
