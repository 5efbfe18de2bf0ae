#include "study/session/trial_metrics.hpp"

#include <initializer_list>
#include <span>
#include <string>

#include "common/check.hpp"

namespace heritage::study {

namespace {

Metric metric_of(const MetricSpec& spec, double value) { return {std::string(spec.name), value, std::string(spec.unit)}; }

// The table's metrics with these values, one per row in the table's order.
std::vector<Metric> with_units(std::span<const MetricSpec> specs, std::initializer_list<double> values) {
  CHECK(specs.size() == values.size());
  std::vector<Metric> out;
  out.reserve(specs.size());
  auto value = values.begin();
  for (const MetricSpec& spec : specs) out.push_back(metric_of(spec, *value++));
  return out;
}

}  // namespace

Metric servo_overruns_metric(std::uint64_t overruns) {
  return metric_of(kServoOverrunsMetric, static_cast<double>(overruns));
}

Metric ended_by_experimenter_metric() { return metric_of(kEndedByExperimenterMetric, 1.0); }

std::vector<Metric> trial_metrics(const engine::Model& model, const engine::State& state,
                                  const BehaviourCounts& behaviour) {
  if (model.scene().embroidery) {
    const auto m = engine::embroidery_metrics(model, state);
    return with_units(kEmbroideryMetrics,
                      {m.tct_s, m.error_rate_percent, m.mean_error_mm, m.max_error_mm, static_cast<double>(m.stitched),
                       static_cast<double>(m.targets), static_cast<double>(behaviour.camera_checks),
                       static_cast<double>(behaviour.retries)});
  }
  CHECK(model.scene().glazing.has_value());
  const auto m = engine::glazing_metrics(model, state);
  return with_units(kGlazingMetrics,
                    {m.tct_s, m.uneven_percent, m.cv, 100.0 * m.coverage_fraction, m.mean_thickness_m * 1e6});
}

}  // namespace heritage::study
