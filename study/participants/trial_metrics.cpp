#include "study/participants/trial_metrics.hpp"

#include "common/check.hpp"

namespace heritage::study::participants {

std::vector<std::pair<std::string, double>> trial_metrics(const engine::Model& model, const engine::State& state,
                                                          const BehaviourCounts& behaviour) {
  if (model.scene().embroidery) {
    const auto m = engine::embroidery_metrics(model, state);
    return {{"tct_s", m.tct_s},
            {"error_rate_percent", m.error_rate_percent},
            {"mean_error_mm", m.mean_error_mm},
            {"max_error_mm", m.max_error_mm},
            {"stitched", static_cast<double>(m.stitched)},
            {"targets", static_cast<double>(m.targets)},
            {"camera_checks", static_cast<double>(behaviour.camera_checks)},
            {"retries", static_cast<double>(behaviour.retries)}};
  }
  CHECK(model.scene().glazing.has_value());
  const auto m = engine::glazing_metrics(model, state);
  return {{"tct_s", m.tct_s},
          {"error_rate_percent", m.uneven_percent},
          {"glaze_cv", m.cv},
          {"coverage_percent", 100.0 * m.coverage_fraction},
          {"mean_thickness_um", m.mean_thickness_m * 1e6}};
}

std::string metric_unit(const std::string& metric) {
  auto ends = [&](const char* suffix) {
    const std::string s = suffix;
    return metric.size() > s.size() && metric.compare(metric.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("_s")) return "s";
  if (ends("_percent")) return "percent";
  if (ends("_mm")) return "mm";
  if (ends("_um")) return "um";
  return "1";
}

}  // namespace heritage::study::participants
