// The synthetic questionnaire response model of simulated participants: a
// documented model, not data. NASA-TLX ratings and the 7-point realism item
// follow from what the participant experienced in the trial (camera checks,
// retries, force exerted, time pressure, errors, the shading model shown),
// plus an individual bias and item noise, and are quantised as the
// instruments require (TLX: 0-100 in steps of 5; weights from 15 pairwise
// choices; realism: integers 1-7). The coefficients are assumptions chosen
// so that the seed's reported direction of effects can emerge; they are
// listed in protocols/paper-replication.md.
#pragma once

#include <array>
#include <string>

#include "study/participants/population.hpp"
#include "study/participants/trial_runner.hpp"

namespace heritage::study::participants {

// Subscale order: mental, physical, temporal, performance, effort, frustration.
inline constexpr std::array<const char*, 6> kTlxScales = {"mental", "physical", "temporal",
                                                          "performance", "effort", "frustration"};

struct TlxAnswer {
  std::array<int, 6> ratings{};  // 0..100, multiples of 5
  // How much each subscale loaded the person: in a pairwise comparison the
  // more important one is chosen (choose()).
  std::array<double, 6> importance{};
  int choose(int a, int b) const { return importance[static_cast<size_t>(a)] >= importance[static_cast<size_t>(b)] ? a : b; }
};

struct ResponseContext {
  Experience experience;
  bool haptics = false;
  engine::TaskKind task = engine::TaskKind::glazing;  // glazing the porcelain or embroidering the silk
  engine::ShadingModel shader = engine::ShadingModel::cook_torrance;  // the task material's shading
  int targets = 1;       // stitches (or 1 for glazing), to normalise counts
};

TlxAnswer answer_tlx(const ResponseContext& ctx, const Traits& traits, Rng& rng);
int answer_realism(const ResponseContext& ctx, const Traits& traits, Rng& rng);

}  // namespace heritage::study::participants
