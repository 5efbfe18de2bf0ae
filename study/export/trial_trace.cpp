#include "study/export/trial_trace.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "engine/model.hpp"
#include "engine/state.hpp"
#include "engine/step.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/trial_metrics.hpp"

namespace heritage::study {

namespace {

using common::Result;

constexpr double kReplayPeriod_s = 1e-3;  // the servo rate the sessions and simulations run at

Result<store::TelemetryTrial> pick_trial(store::Database& db, const std::string& code, const std::string& task,
                                         std::optional<int> trial_index) {
  auto trials = store::telemetry_trials(db, code, task);
  HERITAGE_TRY(trials);
  if (trials->empty())
    return common::bad_input("--participant", "", "participant '" + code + "' has no telemetry in task '" + task + "'");
  const store::TelemetryTrial* pick = nullptr;
  for (const auto& t : *trials) {
    if (trial_index ? t.trial_index == *trial_index : (!t.practice && t.status == "completed" && !pick)) pick = &t;
  }
  if (trial_index && !pick)
    return common::bad_input("--trial", "", "participant '" + code + "' has no trial " + std::to_string(*trial_index) +
                                                " with telemetry in task '" + task + "'");
  return pick ? *pick : trials->front();
}

std::vector<PuncturePhases> puncture_phases(const TrialTrace& trace, const std::vector<store::EventRecord>& events) {
  std::vector<PuncturePhases> out;
  const auto& samples = trace.telemetry.samples;
  const double end_s = samples.empty() ? 0.0 : samples.back().t_s;
  const double drop_s = trace.hoop->puncture.drop_time_s;
  for (std::size_t k = 0; k < events.size(); ++k) {
    if (events[k].kind != "puncture") continue;
    const auto data = nlohmann::json::parse(events[k].data_json, nullptr, false);
    PuncturePhases p;
    p.reentry = data.is_object() && data.value("flag", false);
    p.pop_force_N = data.is_object() ? data.value("value", 0.0) : 0.0;
    p.yield_s = events[k].t_s;
    p.friction_s = p.reentry ? p.yield_s : p.yield_s + drop_s;
    p.deformation_s = p.yield_s;
    if (!p.reentry) {
      // Back from the pop to the last sample at or above the fabric plane.
      auto i = static_cast<std::ptrdiff_t>(std::upper_bound(samples.begin(), samples.end(), p.yield_s,
                                                            [](double t, const TelemetrySample& s) { return t < s.t_s; }) -
                                           samples.begin()) - 1;
      while (i > 0 && trace.depth_m(static_cast<std::size_t>(i)) > 0) --i;
      if (i >= 0) p.deformation_s = samples[static_cast<std::size_t>(i)].t_s;
    }
    p.exit_s = std::max(end_s, p.yield_s);  // the last puncture may end the task after the last sample
    for (std::size_t j = k + 1; j < events.size(); ++j)
      if (events[j].kind == "hole_exit" || events[j].kind == "puncture") {
        p.exit_s = events[j].t_s;
        break;
      }
    p.friction_s = std::min(p.friction_s, p.exit_s);
    out.push_back(p);
  }
  return out;
}

GlazeReplay replay_glaze(const engine::Model& model, const StoredTrialTelemetry& t) {
  engine::State state = engine::make_state(model);
  auto tick = [&](const glm::dvec3& p, const glm::dvec3& v, std::uint32_t buttons) {
    engine::DeviceSample s;
    s.position_m = p;
    s.velocity_m_per_s = v;
    s.buttons = buttons;
    s.time_s = state.time_s;
    s.tick = state.tick;
    engine::step(model, state, s, kReplayPeriod_s);
    state.events.clear();
  };
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    const TelemetrySample& b = t.samples[i];
    if (i == 0) {
      tick(b.position_m, b.velocity_m_per_s, b.buttons);
      continue;
    }
    const TelemetrySample& a = t.samples[i - 1];
    const int n = std::max(1, static_cast<int>(std::lround((b.t_s - a.t_s) / kReplayPeriod_s)));
    for (int k = 1; k <= n; ++k) {
      const double u = static_cast<double>(k) / n;
      tick(a.position_m + u * (b.position_m - a.position_m), a.velocity_m_per_s + u * (b.velocity_m_per_s - a.velocity_m_per_s),
           k == n ? b.buttons : a.buttons);
    }
  }
  GlazeReplay g;
  const auto& map = *model.glaze_map();
  g.width = map.width();
  g.height = map.height();
  g.thickness_m = state.glaze->thickness_m;
  g.target_band_begin = map.task().target_band_begin;
  g.target_band_end = map.task().target_band_end;
  g.replay_cv = engine::glazing_metrics(model, state).cv;
  return g;
}

}  // namespace

Result<TrialTrace> load_trial_trace(store::Database& db, const std::string& code, const std::string& task,
                                    std::optional<int> trial_index) {
  TrialTrace trace;
  auto trial = pick_trial(db, code, task, trial_index);
  HERITAGE_TRY(trial);
  trace.trial = std::move(*trial);
  auto telemetry = read_trial_telemetry(db, trace.trial.trial_id);
  HERITAGE_TRY(telemetry);
  trace.telemetry = std::move(*telemetry);

  auto protocol = store::study_protocol(db);
  HERITAGE_TRY(protocol);
  const Task* spec = protocol->find_task(task);
  if (!spec) return common::bad_input("--task", "", "the study has no task '" + task + "'");
  std::optional<std::string> shader;
  const auto condition = nlohmann::json::parse(trace.trial.condition_json, nullptr, false);
  if (condition.is_object() && condition.contains("shader_override") && condition["shader_override"].is_string())
    shader = condition["shader_override"].get<std::string>();
  auto scene = scene_for_task(*protocol, *spec, shader);
  HERITAGE_TRY(scene);

  if (scene->hoop) {
    trace.hoop = scene->hoop;
    auto events = store::trial_events(db, trace.trial.trial_id);
    HERITAGE_TRY(events);
    trace.punctures = puncture_phases(trace, *events);
  }
  if (scene->glazing) {
    auto model = engine::Model::build(*scene);
    HERITAGE_TRY(model);
    trace.glaze = replay_glaze(*model, trace.telemetry);
    auto metrics = store::trial_metrics(db, trace.trial.trial_id);
    HERITAGE_TRY(metrics);
    for (const auto& m : *metrics)
      if (m.name == "glaze_cv") trace.glaze->stored_cv = m.value;
  }
  return trace;
}

}  // namespace heritage::study
