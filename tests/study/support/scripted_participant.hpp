// A deterministic participant for the session, crash and export tests: it
// drives the session API exactly as a simulated participant would (enroll,
// resume, trials with events and telemetry through the logger, TLX and
// realism, complete), with every value and timestamp a function of the seed
// and its place in the study, so a resumed run reproduces an uninterrupted one.
#pragma once

#include <string>
#include <vector>

#include "common/clock.hpp"
#include "study/enrollment/enrollment.hpp"
#include "study/enrollment/random_stream.hpp"
#include "study/logger/logger.hpp"
#include "study/session/session.hpp"

namespace heritage::testing {

struct ScriptOptions {
  std::uint64_t seed = 1;
  study::LoggerChannels* channels = nullptr;  // with logger: events and telemetry per trial
  study::Logger* logger = nullptr;
  int events_per_trial = 3;
  int samples_per_trial = 50;  // at 1 kHz; the logger keeps the protocol's rate
};

inline std::string at(int ordinal, int a, int b) { return common::virtual_utc(ordinal * 10000.0 + a * 100.0 + b); }

inline std::vector<study::Metric> scripted_metrics(std::uint64_t seed, const std::string& code, const std::string& task,
                                                   int trial_index) {
  study::RandomStream r(seed, "metrics/" + code + "/" + task + "/" + std::to_string(trial_index));
  return {{"tct_s", 40.0 + static_cast<double>(r.below(60000)) / 1000.0, "s"},
          {"error_rate_percent", static_cast<double>(r.below(2000)) / 100.0, "percent"},
          {"uniformity_percent", static_cast<double>(r.below(10000)) / 100.0, "percent"}};
}

inline study::TlxResponse scripted_tlx(std::uint64_t seed, const std::string& code, const std::string& task) {
  study::RandomStream r(seed, "tlx/" + code + "/" + task);
  study::TlxResponse t;
  for (auto& v : t.ratings) v = 5.0 * static_cast<double>(r.below(21));
  std::array<study::TlxDimension, 15> choices{};
  const auto pairs = study::tlx_pairs();
  for (size_t k = 0; k < 15; ++k) choices[k] = r.below(2) ? pairs[k].first : pairs[k].second;
  t.weights = *study::tlx_weights_from_choices(choices);
  return t;
}

inline common::Status run_participant(study::store::Database& db, const study::Protocol& p, int ordinal,
                                      const ScriptOptions& o) {
  auto codes = study::enrolled_codes(db);
  HERITAGE_TRY(codes);
  if (static_cast<int>(codes->size()) <= ordinal) {
    CHECK_EQ(static_cast<int>(codes->size()), ordinal);
    study::EnrollRequest req;
    req.gender = ordinal % 2 ? 'M' : 'F';
    req.age_years = 20 + ordinal % 15;
    req.simulated = true;
    auto e = study::enroll(db, p, req, {at(ordinal, 0, 0), "test", study::seeded_code_source(o.seed)});
    HERITAGE_TRY(e);
    codes->push_back(e->code);
  }
  const std::string code = (*codes)[static_cast<size_t>(ordinal)];
  auto s = study::Session::open(db, p, code, "test");
  HERITAGE_TRY(s);
  HERITAGE_TRY(s->resume(at(ordinal, 99, 0)));
  for (;;) {
    auto next = s->next();
    HERITAGE_TRY(next);
    if (next->kind == study::NextStep::Kind::finished) return {};
    if (next->kind == study::NextStep::Kind::trial) {
      const int pos = next->task_position, idx = next->trial_index;
      auto trial = s->begin_trial(at(ordinal, 1 + pos, 10 * idx));
      HERITAGE_TRY(trial);
      if (o.channels) {
        for (int k = 0; k < o.events_per_trial; ++k) {
          engine::Event e;
          e.kind = k % 2 ? engine::EventKind::contact_end : engine::EventKind::contact_begin;
          e.tick = static_cast<std::uint64_t>(k);
          e.time_s = 0.01 * k;
          e.value = k;
          o.channels->offer_event({trial->trial_id, e});
        }
        for (int k = 0; k < o.samples_per_trial; ++k) {
          study::TelemetrySample t;
          t.t_s = 0.001 * k;
          t.position_m = {0.001 * k, 0, 0};
          o.channels->offer_sample({trial->trial_id, t});
        }
      }
      study::FlushFn flush;
      if (o.logger) flush = [&] { return o.logger->flush(); };
      HERITAGE_TRY(s->end_trial(*trial, scripted_metrics(o.seed, code, trial->task_id, idx), at(ordinal, 1 + pos, 10 * idx + 5),
                                flush));
      continue;
    }
    // Questionnaires.
    for (const auto& [task, instrument] : next->pending) {
      int k = 0;  // stamped by task place and instrument, so a resumed run stamps the same
      for (const auto& t : s->condition().tasks)
        if (t.task_id == task) k = 2 * t.position + (instrument == study::Questionnaire::nasa_tlx ? 0 : 1);
      if (instrument == study::Questionnaire::nasa_tlx)
        HERITAGE_TRY(s->record_tlx(task, scripted_tlx(o.seed, code, task), at(ordinal, 50, k)));
      else
        HERITAGE_TRY(s->record_realism(task, 1 + static_cast<int>(study::RandomStream(o.seed, "realism/" + code + task).below(7)),
                                       at(ordinal, 50, k)));
    }
    HERITAGE_TRY(s->complete(at(ordinal, 60, 0)));
  }
}

}  // namespace heritage::testing
