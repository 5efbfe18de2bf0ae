#include "study/participants/response_model.hpp"

#include <boost/random/normal_distribution.hpp>

#include <algorithm>
#include <cmath>

namespace heritage::study::participants {

namespace {

double gauss(Rng& rng, double sd) {
  boost::random::normal_distribution<double> n(0.0, sd);
  return sd > 0 ? n(rng) : 0.0;
}

int quantise_tlx(double x) { return static_cast<int>(std::clamp(5.0 * std::round(x / 5.0), 0.0, 100.0)); }

}  // namespace

TlxAnswer answer_tlx(const ResponseContext& ctx, const Traits& t, Rng& rng) {
  const Experience& e = ctx.experience;
  const double per_target = 1.0 / std::max(1, ctx.targets);
  const double checks = e.camera_checks * per_target;   // checks per target
  const double retries = e.retries * per_target;
  const double pressure = std::clamp(e.time_pressure, 0.0, 1.5);
  const double force = std::clamp(e.mean_force_N, 0.0, 3.3);
  // Expected rating per subscale (0-100): a floor plus what the trial did.
  const std::array<double, 6> expected = {
      30.0 + 25.0 * checks + 40.0 * e.error_fraction,       // mental: uncertainty and errors
      12.0 + 35.0 * force + (ctx.haptics ? 10.0 : 0.0),     // physical: force exerted, holding a stylus
      25.0 + 35.0 * pressure,                               // temporal: share of the time limit used
      15.0 + 120.0 * e.error_fraction,                      // performance (good -> poor)
      30.0 + 20.0 * checks + 40.0 * retries + 15.0 * pressure,  // effort
      12.0 + 40.0 * checks + 60.0 * retries + 60.0 * e.error_fraction,  // frustration
  };
  TlxAnswer a;
  for (size_t i = 0; i < 6; ++i) {
    a.ratings[i] = quantise_tlx(expected[i] + t.tlx_bias + gauss(rng, t.tlx_noise));
    a.importance[i] = expected[i] + gauss(rng, 15.0);  // what matters is what loaded the person most
  }
  return a;
}

int answer_realism(const ResponseContext& ctx, const Traits& t, Rng& rng) {
  // How well the shading model matches the material's real reflectance: the
  // anisotropic highlight that follows the threads for silk, Fresnel + GGX
  // for glaze. Blinn-Phong gives silk a plastic look (the seed's ablation).
  double base = 4.0;
  using engine::ShadingModel;
  switch (ctx.task) {
    case engine::TaskKind::embroidery:
      base = ctx.shader == ShadingModel::kajiya_kay ? 5.6 : ctx.shader == ShadingModel::blinn_phong ? 3.2 : 4.0;
      break;
    case engine::TaskKind::glazing: base = ctx.shader == ShadingModel::cook_torrance ? 5.4 : 4.2; break;
  }
  if (ctx.haptics) base += 0.5;  // feeling the fabric give adds to the impression of silk or porcelain
  const double r = base + t.realism_bias + gauss(rng, 0.6);
  return static_cast<int>(std::clamp(std::round(r), 1.0, 7.0));
}

}  // namespace heritage::study::participants
