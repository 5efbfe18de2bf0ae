// The allocation sequence: balance at every prefix, determinism per seed,
// no position bias (chi-square over many seeds, Bonferroni-corrected),
// balanced within orders and override subsets, the table size, and that
// enrollment reveals rows in order without ever exposing the sealed rest.
#include <boost/math/distributions/chi_squared.hpp>

#include <map>
#include <set>

#include "study/enrollment/allocation.hpp"
#include "study/enrollment/enrollment.hpp"
#include "study/session/session.hpp"
#include "study/store/audit.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage::study {
namespace {

class AllocationTest : public testing::HeritageTest {
 protected:
  Protocol protocol(const std::function<void(nlohmann::json&)>& change = {}) {
    auto j = testing::replication_json();
    if (change) change(j);
    // appends: GCC 12 -O3 flags "x" + std::string&& as -Wrestrict (a false positive)
    const std::string name = std::string("p").append(std::to_string(counter_++));
    return testing::load_or_die(testing::write_protocol(scratch() / name, j));
  }
  int counter_ = 0;
};

std::string mode_of(const AllocationRow& r) { return r.arm.at(0).second; }

double chi_square_p(double statistic, int df) {
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(df), statistic));
}

TEST_F(AllocationTest, TableIsAtLeastTheFactorTimesNPerStratumInWholeBlocks) {
  const Protocol p = protocol();
  auto rows = generate_allocation(p);
  ASSERT_TRUE(rows.ok()) << rows.error().message();
  std::map<std::string, int> per_stratum;
  std::map<std::pair<std::string, int>, int> block_fill;
  for (const auto& r : *rows) {
    ++per_stratum[r.stratum];
    ++block_fill[{r.stratum, r.block_index}];
  }
  EXPECT_EQ(per_stratum.size(), 3u);  // F, M, X
  for (const auto& [s, n] : per_stratum) EXPECT_GE(n, static_cast<int>(std::ceil(1.25 * 120))) << s;
  for (const auto& r : *rows) EXPECT_EQ((block_fill[{r.stratum, r.block_index}]), r.block_size);
  // Slots are 1..n with no gap.
  for (size_t i = 0; i < rows->size(); ++i) EXPECT_EQ((*rows)[i].slot, static_cast<int>(i) + 1);
}

TEST_F(AllocationTest, DeterministicPerSeedAndDifferentAcrossSeeds) {
  const Protocol a = protocol();
  const Protocol b = protocol();
  const Protocol c = protocol([](nlohmann::json& j) { j["seed"] = 20260602; });
  auto ra = generate_allocation(a), rb = generate_allocation(b), rc = generate_allocation(c);
  ASSERT_TRUE(ra.ok() && rb.ok() && rc.ok());
  EXPECT_EQ(*ra, *rb);
  EXPECT_NE(*ra, *rc);
  int differing_arms = 0;
  for (size_t i = 0; i < std::min(ra->size(), rc->size()); ++i) differing_arms += (*ra)[i].arm != (*rc)[i].arm;
  EXPECT_GT(differing_arms, 50);  // not a shifted copy
}

TEST_F(AllocationTest, EveryPrefixOfEachStratumIsBalancedWithinHalfTheLargestBlock) {
  // N = 120 with alternating strata, through real enrollment.
  const Protocol p = protocol();
  const auto db_path = scratch() / "s.db";
  ASSERT_TRUE(testing::create_test_study(db_path, p).ok());
  auto db = store::open_study(db_path);
  ASSERT_TRUE(db.ok());
  const int half_block = *std::max_element(p.stratification.block_sizes.begin(), p.stratification.block_sizes.end()) / 2;
  std::map<std::string, std::map<std::string, int>> counts;
  std::map<std::string, int> sub_arm;
  for (int i = 0; i < 120; ++i) {
    EnrollRequest r;
    r.gender = i % 2 ? 'M' : 'F';
    r.age_years = 18 + i % 18;
    auto e = enroll(*db, p, r, {common::virtual_utc(i), "test", seeded_code_source(7)});
    ASSERT_TRUE(e.ok()) << e.error().message();
    auto& c = counts[e->allocation.stratum];
    ++c[mode_of(e->allocation)];
    EXPECT_LE(std::abs(c["visual_only"] - c["multimodal"]), half_block) << "prefix " << i + 1;
    if (e->allocation.sub_arm) ++sub_arm[e->allocation.stratum];
  }
  for (const auto& [stratum, c] : counts) {
    EXPECT_EQ(c.at("visual_only") + c.at("multimodal"), 60);
    EXPECT_LE(std::abs(c.at("visual_only") - c.at("multimodal")), half_block);
  }
  // 20 of the planned 60 multimodal: one in three per stratum, balanced in mini-blocks of 3.
  int total_sub = 0, multimodal = 0;
  for (const auto& [stratum, n] : sub_arm) total_sub += n;
  for (const auto& [stratum, c] : counts) multimodal += c.at("multimodal");
  EXPECT_LE(std::abs(3 * total_sub - multimodal), 2 * 3) << total_sub << " of " << multimodal;
}

TEST_F(AllocationTest, NoPositionBiasOverManySeeds) {
  // Under correct permuted blocks, P(arm = visual_only) is 1/2 at every
  // position of every block size, block sizes are drawn uniformly, the first
  // within order is 1/2 at each arm position, and a multimodal slot is in the
  // Blinn-Phong subset with probability 1/3. Four chi-square tests, Bonferroni.
  constexpr int kSeeds = 200;
  std::map<std::pair<int, int>, std::array<int, 2>> by_position;  // (block size, position) -> [visual, multimodal]
  std::map<int, int> block_sizes;
  std::map<int, std::array<int, 2>> order_by_arm_index;  // index within the arm's sequence (mod 6) -> [order0, order1]
  std::map<int, std::array<int, 2>> sub_by_index;        // multimodal index (mod 6) -> [in subset, not]
  nlohmann::json base = testing::replication_json();
  const auto dir = scratch() / "seeds";
  const Protocol p0 = testing::load_or_die(testing::write_protocol(dir, base));
  for (int s = 0; s < kSeeds; ++s) {
    Protocol p = p0;
    p.seed = 1000003ULL * static_cast<std::uint64_t>(s) + 17;
    auto rows = generate_allocation(p);
    ASSERT_TRUE(rows.ok());
    std::map<std::string, int> block_start;
    std::map<std::string, std::map<std::string, int>> arm_index;
    std::set<std::pair<std::string, int>> counted_blocks;
    for (const auto& r : *rows) {
      if (!block_start.count(r.stratum) || r.block_index != (*rows)[static_cast<size_t>(block_start[r.stratum] - 1)].block_index)
        block_start[r.stratum] = r.slot;
      const int pos = r.slot - block_start[r.stratum];
      ++by_position[{r.block_size, pos}][mode_of(r) == "visual_only" ? 0 : 1];
      if (counted_blocks.insert({r.stratum, r.block_index}).second) ++block_sizes[r.block_size];
      const int k = arm_index[r.stratum][mode_of(r)]++;
      if (k < 60) ++order_by_arm_index[k % 6][r.within_order.front() == "ceramic" ? 0 : 1];
      if (mode_of(r) == "multimodal" && k < 60) ++sub_by_index[k % 6][r.sub_arm ? 0 : 1];
    }
  }
  const double alpha = 0.001 / 4;
  double chi = 0;
  int df = 0;
  for (const auto& [cell, c] : by_position) {
    const double n = c[0] + c[1];
    ASSERT_GE(n / 2, 5.0);  // cells large enough; none pooled
    chi += (c[0] - n / 2) * (c[0] - n / 2) / (n / 2) + (c[1] - n / 2) * (c[1] - n / 2) / (n / 2);
    ++df;
  }
  EXPECT_EQ(df, 2 + 4 + 6);
  EXPECT_GT(chi_square_p(chi, df), alpha) << "arm by block position, chi2 = " << chi;

  double total = 0;
  for (const auto& [b, n] : block_sizes) total += n;
  double chi_b = 0;
  for (const auto& [b, n] : block_sizes) chi_b += (n - total / 3) * (n - total / 3) / (total / 3);
  EXPECT_EQ(block_sizes.size(), 3u);
  EXPECT_GT(chi_square_p(chi_b, 2), alpha) << "block sizes, chi2 = " << chi_b;

  double chi_o = 0;
  for (const auto& [k, c] : order_by_arm_index) {
    const double n = c[0] + c[1];
    chi_o += (c[0] - n / 2) * (c[0] - n / 2) / (n / 2) + (c[1] - n / 2) * (c[1] - n / 2) / (n / 2);
  }
  EXPECT_GT(chi_square_p(chi_o, static_cast<int>(order_by_arm_index.size())), alpha) << "within order, chi2 = " << chi_o;

  double chi_s = 0;
  for (const auto& [k, c] : sub_by_index) {
    const double n = c[0] + c[1];
    chi_s += (c[0] - n / 3) * (c[0] - n / 3) / (n / 3) + (c[1] - 2 * n / 3) * (c[1] - 2 * n / 3) / (2 * n / 3);
  }
  EXPECT_GT(chi_square_p(chi_s, static_cast<int>(sub_by_index.size())), alpha) << "sub-arm, chi2 = " << chi_s;
}

TEST_F(AllocationTest, ABiasedSequenceFailsTheSameChiSquare) {
  // The statistic above can fail: always putting visual_only first in a
  // block gives an overwhelming chi-square.
  const double n = 1000;
  const double chi = 2 * (n - n / 2) * (n - n / 2) / (n / 2);
  EXPECT_LT(chi_square_p(chi, 12), 1e-6);
}

TEST_F(AllocationTest, WithinOrdersAreBalancedPerArmAndStratum) {
  const Protocol p = protocol();
  auto rows = generate_allocation(p);
  ASSERT_TRUE(rows.ok());
  std::map<std::pair<std::string, std::string>, std::map<std::string, int>> seen;
  for (const auto& r : *rows) {
    auto& c = seen[{r.stratum, mode_of(r)}];
    ++c[r.within_order.front()];
    EXPECT_LE(std::abs(c["ceramic"] - c["embroidery"]), 1);  // 2 orders, cycles of 2
  }
}

TEST_F(AllocationTest, LatinSquareOrdersAreWilliamsRows) {
  Protocol p = protocol();
  p.within[0].levels = {"a", "b", "c", "d"};
  p.within[0].order = OrderScheme::latin_square;
  const auto orders = within_orders(p);
  ASSERT_EQ(orders.size(), 4u);
  // Each level once per position, and each ordered pair adjacent exactly once.
  std::map<std::pair<std::string, std::string>, int> adjacent;
  for (size_t pos = 0; pos < 4; ++pos) {
    std::set<std::string> col;
    for (const auto& o : orders) col.insert(o[pos]);
    EXPECT_EQ(col.size(), 4u);
  }
  for (const auto& o : orders)
    for (size_t i = 0; i + 1 < o.size(); ++i) ++adjacent[{o[i], o[i + 1]}];
  EXPECT_EQ(adjacent.size(), 12u);
  for (const auto& [pair, n] : adjacent) EXPECT_EQ(n, 1);
  p.within[0].levels = {"a", "b", "c"};
  EXPECT_EQ(within_orders(p).size(), 6u);  // odd k: the square and its mirror
  p.within[0].order = OrderScheme::fixed;
  EXPECT_EQ(within_orders(p), (std::vector<std::vector<std::string>>{{"a", "b", "c"}}));
}

TEST_F(AllocationTest, UnequalRatiosHoldInEveryBlock) {
  const Protocol p = protocol([](nlohmann::json& j) {
    j["design"]["between"][0]["ratio"] = {1, 2};
    j["design"]["stratification"]["block_sizes"] = {3, 6};
    j["design"]["overrides"] = nlohmann::json::array();
  });
  auto rows = generate_allocation(p);
  ASSERT_TRUE(rows.ok());
  std::map<std::pair<std::string, int>, std::array<int, 2>> blocks;
  for (const auto& r : *rows) ++blocks[{r.stratum, r.block_index}][mode_of(r) == "visual_only" ? 0 : 1];
  for (const auto& [b, c] : blocks) EXPECT_EQ(2 * c[0], c[1]);
}

TEST_F(AllocationTest, AgeBandsMakeStrataAndAnAgeOutsideThemIsRefused) {
  const Protocol p = protocol([](nlohmann::json& j) {
    j["design"]["stratification"]["variables"] = {"gender", "age_band"};
    j["design"]["stratification"]["age_bands"] = {{{"name", "18-25"}, {"min_years", 18}, {"max_years", 25}},
                                                   {{"name", "26-35"}, {"min_years", 26}, {"max_years", 35}}};
  });
  EXPECT_EQ(strata(p), (std::vector<std::string>{"F/18-25", "F/26-35", "M/18-25", "M/26-35", "X/18-25", "X/26-35"}));
  EXPECT_EQ(*stratum_for(p, 'M', 30), "M/26-35");
  auto outside = stratum_for(p, 'F', 40);
  ASSERT_FALSE(outside.ok());
  EXPECT_EQ(outside.error().exit_code(), 2);
  EXPECT_NE(outside.error().message().find("--age"), std::string::npos);
  EXPECT_FALSE(stratum_for(p, 'F', std::nullopt).ok());
}

TEST_F(AllocationTest, EnrollmentRevealsOnlyItsOwnRowAndAuditsIt) {
  const Protocol p = protocol();
  const auto db_path = scratch() / "s.db";
  ASSERT_TRUE(testing::create_test_study(db_path, p).ok());
  auto db = store::open_study(db_path);
  ASSERT_TRUE(db.ok());
  auto e = enroll(*db, p, {'F', 22, false, std::nullopt}, {common::virtual_utc(1), "test", seeded_code_source(1)});
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->allocation.stratum, "F");
  EXPECT_EQ(e->allocation.stratum_position, 1);
  auto q = db->prepare("SELECT count(*) FROM allocation WHERE participant_id IS NOT NULL OR revealed_utc IS NOT NULL");
  ASSERT_TRUE(q.ok());
  ASSERT_TRUE(*q->step());
  EXPECT_EQ(q->column_int(0), 1);
  auto a = db->prepare("SELECT action FROM audit_log ORDER BY seq");
  ASSERT_TRUE(a.ok());
  std::vector<std::string> actions;
  while (*a->step()) actions.push_back(a->column_text(0));
  EXPECT_EQ(actions, (std::vector<std::string>{"study_init", "enroll", "reveal", "transition"}));
  // Codes are random-looking and not sequential.
  auto e2 = enroll(*db, p, {'F', 23, false, std::nullopt}, {common::virtual_utc(2), "test", seeded_code_source(1)});
  ASSERT_TRUE(e2.ok());
  EXPECT_NE(e->code, e2->code);
  EXPECT_EQ(e->code.size(), 11u);
  EXPECT_EQ(e2->allocation.stratum_position, 2);
}

TEST_F(AllocationTest, ExhaustedStratumIsAClearFailure) {
  const Protocol p = protocol([](nlohmann::json& j) {
    j["design"]["target_n"] = 2;
    j["design"]["stratification"]["block_sizes"] = {2};
    j["design"]["stratification"]["table_factor"] = 1.2;
    j["design"]["overrides"] = nlohmann::json::array();
  });
  const auto db_path = scratch() / "s.db";
  ASSERT_TRUE(testing::create_test_study(db_path, p).ok());
  auto db = store::open_study(db_path);
  ASSERT_TRUE(db.ok());
  const int rows = minimum_rows_per_stratum(p);
  EXPECT_EQ(rows, 3);  // ceil(1.2 * 2)
  int enrolled = 0;
  for (int i = 0; i < 10; ++i) {
    auto e = enroll(*db, p, {'X', 30, false, std::nullopt}, {common::virtual_utc(i), "test", seeded_code_source(3)});
    if (!e.ok()) {
      EXPECT_NE(e.error().message().find("exhausted"), std::string::npos);
      break;
    }
    ++enrolled;
  }
  EXPECT_EQ(enrolled, 4);  // two whole blocks of 2 cover the 3 rows
}

}  // namespace
}  // namespace heritage::study
