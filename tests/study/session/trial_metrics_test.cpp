// The metric-unit declarations (study/session/trial_metrics.hpp): the quality
// metrics' rows, and data_schema/trial_metrics.md naming every declared
// metric with its unit.
#include "study/session/trial_metrics.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "study/store/trial_quality.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study {
namespace {

TEST(TrialMetrics, QualityMetricsCarryTheirDeclaredUnits) {
  const Metric overruns = servo_overruns_metric(7);
  EXPECT_EQ(overruns.name, "servo_overruns");
  EXPECT_EQ(overruns.value, 7.0);
  EXPECT_EQ(overruns.unit, "1");
  const Metric ended = ended_by_experimenter_metric();
  EXPECT_EQ(ended.name, "ended_by_experimenter");
  EXPECT_EQ(ended.value, 1.0);
  EXPECT_TRUE(store::is_quality_metric(overruns.name));
  EXPECT_TRUE(store::is_quality_metric(ended.name));
  EXPECT_FALSE(store::is_quality_metric("tct_s"));
}

TEST(TrialMetrics, TheSchemaDocumentNamesEveryDeclaredMetric) {
  std::ifstream in(testing::source_dir() / "data_schema/trial_metrics.md");
  ASSERT_TRUE(in) << "data_schema/trial_metrics.md";
  std::ostringstream s;
  s << in.rdbuf();
  const std::string doc = s.str();
  auto listed = [&](const MetricSpec& m) {
    return doc.find("| `" + std::string(m.name) + "` | " + std::string(m.unit) + " |") != std::string::npos;
  };
  for (const auto& m : kEmbroideryMetrics) EXPECT_TRUE(listed(m)) << "embroidery " << m.name;
  for (const auto& m : kGlazingMetrics) EXPECT_TRUE(listed(m)) << "glazing " << m.name;
  EXPECT_TRUE(listed(kServoOverrunsMetric));
  EXPECT_TRUE(listed(kEndedByExperimenterMetric));
}

}  // namespace
}  // namespace heritage::study
