// The NASA-TLX pair presentation: each of the 15 pairs exactly once with its
// own two dimensions, the same for the same seed, different across seeds,
// and without position bias (chi-square over many seeds).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "study/app/ui/tlx_pair_order.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study::ui {
namespace {

class TlxPairOrderTest : public testing::HeritageTest {};

TEST_F(TlxPairOrderTest, EachPairAppearsOnceWithItsOwnTwoDimensions) {
  const auto pairs = tlx_pairs();
  for (std::uint64_t seed : {0ULL, 1ULL, 20261212ULL, ~0ULL}) {
    const TlxPresentation p = tlx_presentation(seed);
    std::set<int> seen;
    for (const TlxPresentedPair& shown : p) {
      ASSERT_GE(shown.pair_index, 0);
      ASSERT_LT(shown.pair_index, 15);
      EXPECT_TRUE(seen.insert(shown.pair_index).second) << "pair " << shown.pair_index << " shown twice, seed " << seed;
      const auto& pair = pairs[static_cast<std::size_t>(shown.pair_index)];
      const bool as_is = shown.left == pair.first && shown.right == pair.second;
      const bool swapped = shown.left == pair.second && shown.right == pair.first;
      EXPECT_TRUE(as_is || swapped) << "seed " << seed << " pair " << shown.pair_index;
    }
    EXPECT_EQ(seen.size(), 15u);
  }
}

TEST_F(TlxPairOrderTest, SameSeedSamePresentationOtherSeedsDiffer) {
  auto same = [](const TlxPresentation& a, const TlxPresentation& b, bool sides) {
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (a[k].pair_index != b[k].pair_index) return false;
      if (sides && a[k].left != b[k].left) return false;
    }
    return true;
  };
  const TlxPresentation a = tlx_presentation(42);
  EXPECT_TRUE(same(a, tlx_presentation(42), true));
  // Distinct seeds: orders differ, and the sides differ even where we compare per pair.
  int same_order = 0, same_sides = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const TlxPresentation b = tlx_presentation(42 + seed);
    if (same(a, b, false)) ++same_order;
    std::array<TlxDimension, 15> left_a{}, left_b{};
    for (std::size_t k = 0; k < 15; ++k) {
      left_a[static_cast<std::size_t>(a[k].pair_index)] = a[k].left;
      left_b[static_cast<std::size_t>(b[k].pair_index)] = b[k].left;
    }
    if (left_a == left_b) ++same_sides;
  }
  EXPECT_EQ(same_order, 0);  // 15! orders: a repeat among 200 would mean a broken shuffle
  EXPECT_EQ(same_sides, 0);  // 2^15 side patterns: P(any repeat) < 0.7 %
}

TEST_F(TlxPairOrderTest, SeedIsPerParticipantAndTask) {
  const std::uint64_t s = tlx_order_seed(7, "P001", "glazing");
  EXPECT_EQ(s, tlx_order_seed(7, "P001", "glazing"));
  EXPECT_NE(s, tlx_order_seed(7, "P002", "glazing"));
  EXPECT_NE(s, tlx_order_seed(7, "P001", "embroidery"));
  EXPECT_NE(s, tlx_order_seed(8, "P001", "glazing"));
}

TEST_F(TlxPairOrderTest, NoPositionOrSideBias) {
  // Over 3000 seeds: how often each pair is shown first (15 cells, expected
  // 200 each) and how often the lower-numbered dimension is on the left.
  constexpr int kSeeds = 3000;
  std::array<int, 15> first{};
  int lower_left = 0;
  for (int s = 0; s < kSeeds; ++s) {
    // appends: GCC 12 -O3 flags "x" + std::string&& as -Wrestrict (a false positive)
    const std::string code = std::string("P").append(std::to_string(s));
    const TlxPresentation p = tlx_presentation(tlx_order_seed(20261212, code, "embroidery"));
    ++first[static_cast<std::size_t>(p[0].pair_index)];
    for (const auto& shown : p) lower_left += shown.left < shown.right ? 1 : 0;
  }
  double chi2 = 0;
  const double expected = kSeeds / 15.0;
  for (int c : first) chi2 += (c - expected) * (c - expected) / expected;
  // Chi-square, 14 df, upper 0.1 % point 36.12; two tests, Bonferroni -> alpha 0.05 % each (37.7).
  EXPECT_LT(chi2, 37.7);
  // Binomial: 45000 sides, sd 106; |z| < 3.48 is the two-sided 0.05 % bound.
  const double n = kSeeds * 15.0;
  const double z = (lower_left - n / 2) / std::sqrt(n / 4);
  EXPECT_LT(std::abs(z), 3.48) << lower_left << " of " << n;
}

}  // namespace
}  // namespace heritage::study::ui
