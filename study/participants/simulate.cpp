#include "study/participants/simulate.hpp"

#include <boost/random/normal_distribution.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "common/clock.hpp"
#include "engine/model.hpp"
#include "study/enrollment/allocation.hpp"
#include "study/enrollment/enrollment.hpp"
#include "study/logger/logger.hpp"
#include "study/participants/response_model.hpp"
#include "study/participants/trial_runner.hpp"
#include "study/protocol/loader.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "study/questionnaire/nasa_tlx.hpp"
#include "study/session/session.hpp"
#include "study/store/study_store.hpp"

namespace heritage::study::participants {

namespace {

using common::Result;
using common::Status;

// Stream purposes, so each use of randomness has its own stream.
constexpr std::uint64_t kTraitsStream = 0;
constexpr std::uint64_t kDemographicsStream = 1;
constexpr std::uint64_t kTrialStreamBase = 1000;
constexpr std::uint64_t kQuestionnaireStreamBase = 9000;
constexpr double kParticipantSpacing_s = 3600;  // virtual time between participants' sessions

struct Demographics {
  char gender = 'F';
  int age_years = 24;
};

// The seed's sample: 60 women and 60 men, aged 18-35 (mean 24.3, SD 2.8).
Demographics demographics(std::uint64_t seed, int index) {
  Rng rng = participant_stream(seed, static_cast<std::uint64_t>(index), kDemographicsStream);
  boost::random::normal_distribution<double> age(24.3, 2.8);
  Demographics d;
  d.gender = index % 2 == 0 ? 'F' : 'M';
  d.age_years = static_cast<int>(std::clamp(std::round(age(rng)), 18.0, 35.0));
  return d;
}

// One model per (task, shader override), built once and shared read-only.
class ModelCache {
 public:
  explicit ModelCache(bool skip_visual_only) : skip_visual_only_(skip_visual_only) {}
  Status prepare(const Protocol& protocol, const TaskCondition& task) {
    const std::string key = key_of(task);
    if (models_.count(key)) return {};
    const Task* spec = protocol.find_task(task.task_id);
    if (!spec) return common::bad_input(protocol.source_path.string(), "/tasks", "no task '" + task.task_id + "'");
    auto scene = scene_for_task(protocol, *spec, task.shader_override);
    HERITAGE_TRY(scene);
    if (skip_visual_only_) scene->effects = scene->effects.without(engine::Effect::fabric_deformation);
    auto model = engine::Model::build(*scene);
    HERITAGE_TRY(model);
    // apply_protocol has checked that the scene holds one task and its material.
    shaders_[key] = engine::shading_model(scene->task_material(*scene->task_kind())->shading);
    models_[key] = std::make_unique<engine::Model>(std::move(model).value());
    return {};
  }
  const engine::Model& model(const TaskCondition& task) const { return *models_.at(key_of(task)); }
  engine::ShadingModel shader(const TaskCondition& task) const { return shaders_.at(key_of(task)); }

 private:
  static std::string key_of(const TaskCondition& t) { return t.task_id + "|" + t.shader_override.value_or(""); }
  bool skip_visual_only_ = false;
  std::map<std::string, std::unique_ptr<engine::Model>> models_;
  std::map<std::string, engine::ShadingModel> shaders_;
};

struct TaskResult {
  std::vector<TrialOutcome> trials;  // by trial index
  TlxAnswer tlx;
  int realism = 4;
};

struct Work {
  int index = 0;
  std::string code;
  Condition condition;
  std::vector<TaskResult> tasks;  // filled by a worker, by task position
};

void simulate_participant(Work& w, const ModelCache& models, const Protocol& protocol, const Population& population,
                          std::uint64_t seed, bool record_telemetry) {
  const auto index = static_cast<std::uint64_t>(w.index);
  Rng trait_rng = participant_stream(seed, index, kTraitsStream);
  const Traits traits = draw_traits(population, trait_rng);
  w.tasks.resize(w.condition.tasks.size());
  for (const TaskCondition& task : w.condition.tasks) {
    const auto p = static_cast<std::uint64_t>(task.position);
    TaskResult& r = w.tasks[static_cast<size_t>(task.position)];
    TrialSetup setup;
    setup.model = &models.model(task);
    setup.arm.haptics = w.condition.modality.haptics;
    setup.arm.stereo = w.condition.modality.display == "vr_stereo";
    setup.arm.passivity_control = protocol.haptics.passivity_control;
    setup.arm.shader = models.shader(task);
    setup.traits = traits;
    setup.telemetry_rate_Hz = protocol.telemetry_rate_Hz;
    setup.record_telemetry = record_telemetry;
    setup.touch_substeps = population.touch_substeps;
    for (int t = 0; t < task.total_trials(); ++t) {
      // Keyed by (task, trial), not by attempt: a rerun after a crash replays the same trial.
      Rng rng = participant_stream(seed, index, kTrialStreamBase + 100 * p + static_cast<std::uint64_t>(t));
      r.trials.push_back(run_trial(setup, rng));
    }
    // The questionnaire reflects the last counted trial of the task.
    ResponseContext ctx;
    ctx.experience = r.trials.back().experience;
    ctx.haptics = setup.arm.haptics;
    ctx.task = *setup.model->scene().task_kind();
    ctx.shader = setup.arm.shader;
    ctx.targets = setup.model->stencil() ? static_cast<int>(setup.model->stencil()->size()) : 1;
    Rng q = participant_stream(seed, index, kQuestionnaireStreamBase + p);
    r.tlx = answer_tlx(ctx, traits, q);
    r.realism = answer_realism(ctx, traits, q);
  }
}

class Writer {
 public:
  Writer(store::Database& db, const Protocol& protocol, Logger& logger, LoggerChannels& channels, SimulateReport& report)
      : db_(db), protocol_(protocol), logger_(logger), channels_(channels), report_(report) {}

  Status write(const Work& w) {
    auto session = Session::open(db_, protocol_, w.code, "simulate");
    HERITAGE_TRY(session);
    // Virtual time is a function of the participant and the step alone, so a
    // resumed run stamps each row exactly as an uninterrupted one would.
    double clock_s = session_start_s(w);
    auto at = [&] { return common::virtual_utc(clock_s); };
    auto resumed = session->resume(at());
    HERITAGE_TRY(resumed);
    report_.interrupted_trials += resumed->interrupted_trials;
    for (;;) {
      auto next = session->next();
      HERITAGE_TRY(next);
      if (next->kind == NextStep::Kind::trial) {
        const TrialOutcome& outcome =
            w.tasks.at(static_cast<size_t>(next->task_position)).trials.at(static_cast<size_t>(next->trial_index));
        clock_s = trial_start_s(w, next->task_position, next->trial_index);
        auto ref = session->begin_trial(at());
        HERITAGE_TRY(ref);
        for (const auto& e : outcome.events) offer_event({ref->trial_id, e});
        for (const auto& s : outcome.telemetry) offer_sample({ref->trial_id, s});
        clock_s += static_cast<double>(outcome.ticks) * 1e-3;
        HERITAGE_TRY(session->end_trial(*ref, outcome.metrics, at(), [this] { return logger_.flush(); }));
        report_.ticks += outcome.ticks;
        report_.simulated_s += static_cast<double>(outcome.ticks) * 1e-3;
      } else if (next->kind == NextStep::Kind::questionnaires) {
        clock_s = questionnaire_start_s(w);
        for (const auto& [task_id, instrument] : next->pending) {
          const TaskResult& r = result_for(w, task_id);
          clock_s += 45.0 * (instrument == Questionnaire::nasa_tlx ? 1.0 : 0.5);
          if (instrument == Questionnaire::nasa_tlx) {
            HERITAGE_TRY(session->record_tlx(task_id, tlx_response(r.tlx), at()));
          } else {
            HERITAGE_TRY(session->record_realism(task_id, r.realism, at()));
          }
        }
        if (next->pending.empty()) {
          clock_s = questionnaire_start_s(w) + 600.0;
          HERITAGE_TRY(session->complete(at()));
          ++report_.completed_now;
          return {};
        }
      } else {
        if (!is_terminal(session->state())) {
          clock_s = questionnaire_start_s(w) + 600.0;
          HERITAGE_TRY(session->complete(at()));
          ++report_.completed_now;
        }
        return {};
      }
    }
  }

 private:
  TlxResponse tlx_response(const TlxAnswer& a) const {
    TlxResponse r;
    for (size_t i = 0; i < kTlxDimensions; ++i) r.ratings[i] = a.ratings[i];
    if (protocol_.nasa_tlx_weighted) {
      std::array<TlxDimension, 15> choices{};
      const auto pairs = tlx_pairs();
      for (size_t k = 0; k < pairs.size(); ++k)
        choices[k] = static_cast<TlxDimension>(a.choose(static_cast<int>(pairs[k].first), static_cast<int>(pairs[k].second)));
      auto w = tlx_weights_from_choices(choices);
      CHECK(w.ok());
      r.weights = *w;
    }
    return r;
  }
  static constexpr double kBetweenTrials_s = 30.0;  // instructions and set-up before each trial
  static double session_start_s(const Work& w) { return kParticipantSpacing_s * w.index + 60.0; }
  // When trial (position, index) starts: after every earlier trial of the session.
  static double trial_start_s(const Work& w, int position, int index) {
    double t = session_start_s(w);
    for (int p = 0; p < static_cast<int>(w.tasks.size()); ++p)
      for (int i = 0; i < static_cast<int>(w.tasks[static_cast<size_t>(p)].trials.size()); ++i) {
        if (p == position && i == index) return t + kBetweenTrials_s;
        t += kBetweenTrials_s + static_cast<double>(w.tasks[static_cast<size_t>(p)].trials[static_cast<size_t>(i)].ticks) * 1e-3;
      }
    return t;
  }
  static double questionnaire_start_s(const Work& w) {
    return trial_start_s(w, static_cast<int>(w.tasks.size()), 0) + kBetweenTrials_s;
  }
  static const TaskResult& result_for(const Work& w, const std::string& task_id) {
    for (const auto& t : w.condition.tasks)
      if (t.task_id == task_id) return w.tasks.at(static_cast<size_t>(t.position));
    CHECK(false);
    return w.tasks.front();
  }
  // Simulated time may wait for the logger: nothing is dropped.
  void offer_event(const TrialEvent& e) {
    while (!channels_.try_offer_event(e)) std::this_thread::yield();
  }
  void offer_sample(const TrialSample& s) {
    while (!channels_.try_offer_sample(s)) std::this_thread::yield();
  }

  store::Database& db_;
  const Protocol& protocol_;
  Logger& logger_;
  LoggerChannels& channels_;
  SimulateReport& report_;
};

}  // namespace

Result<SimulateReport> simulate_study(const SimulateOptions& options, common::Log& log) {
  const auto wall_start = std::chrono::steady_clock::now();
  SimulateReport report;
  const std::string protocol_file = options.protocol_path.string();
  if (options.jobs < 1 || options.jobs > 256) return common::bad_input("--jobs", "", "must be in [1, 256]");
  if (options.participants && (*options.participants < 1 || *options.participants > 100000))
    return common::bad_input("--participants", "", "must be in [1, 100000]");
  auto given = options.protocol ? Result<Protocol>(*options.protocol) : load_protocol(options.protocol_path);
  HERITAGE_TRY(given);
  auto population_check = parse_population(given->simulation, protocol_file);
  HERITAGE_TRY(population_check);

  std::error_code ec;
  report.resumed = std::filesystem::exists(options.db_path, ec);
  if (!report.resumed) {
    Protocol p = *given;
    p.source_path = std::filesystem::absolute(p.source_path).lexically_normal();
    auto rows = generate_allocation(p);
    HERITAGE_TRY(rows);
    store::CreateOptions create;
    create.at_utc = common::virtual_utc(0);
    create.actor = "simulate";
    create.scratch = options.scratch_database;
    create.populate = [&rows](store::Database& db, const Protocol&) { return write_allocation(db, *rows); };
    HERITAGE_TRY(store::create_study(options.db_path, p, create));
  }
  auto db = store::open_study(options.db_path, /*read_only=*/false, options.scratch_database);
  HERITAGE_TRY(db);
  auto protocol = study_protocol(*db);
  HERITAGE_TRY(protocol);
  if (protocol->source_text != given->source_text)
    return common::bad_input(protocol_file, "",
                             "is not the protocol " + options.db_path.string() + " was created with ('" + protocol->id +
                                 "'); use that protocol or a new database");
  auto population = parse_population(protocol->simulation, protocol_file);
  HERITAGE_TRY(population);
  const std::uint64_t seed = options.seed.value_or(protocol->seed);
  const int target = options.participants.value_or(protocol->target_n);

  // Enrollment, in order, through the study's own API.
  auto codes = enrolled_codes(*db);
  HERITAGE_TRY(codes);
  for (int i = static_cast<int>(codes->size()); i < target; ++i) {
    const Demographics d = demographics(seed, i);
    EnrollRequest request;
    request.gender = d.gender;
    request.age_years = d.age_years;
    request.simulated = true;
    auto s = Session::enroll(*db, *protocol, request,
                             {common::virtual_utc(kParticipantSpacing_s * i), "simulate", seeded_code_source(seed)});
    HERITAGE_TRY(s);
    codes->push_back(s->code());
    ++report.enrolled_now;
  }
  report.total_participants = static_cast<int>(codes->size());

  // The sessions still to run, and the models they need.
  std::vector<Work> work;
  ModelCache models(options.skip_visual_only_effects);
  for (size_t i = 0; i < codes->size(); ++i) {
    auto s = Session::open(*db, *protocol, (*codes)[i], "simulate");
    HERITAGE_TRY(s);
    if (is_terminal(s->state())) continue;
    Work w;
    w.index = static_cast<int>(i);
    w.code = (*codes)[i];
    w.condition = s->condition();
    for (const auto& t : w.condition.tasks) HERITAGE_TRY(models.prepare(*protocol, t));
    work.push_back(std::move(w));
  }

  // Without telemetry no sample is offered: the sample ring need not be the
  // 64 Ki samples (about 8 MB, zeroed per study) a telemetry run needs.
  LoggerChannels channels(1 << 14, options.record_telemetry ? 1 << 16 : 1 << 4);
  LoggerOptions logger_options;
  logger_options.telemetry_rate_Hz = protocol->telemetry_rate_Hz;
  logger_options.scratch = options.scratch_database;
  auto logger = Logger::start(options.db_path, channels, logger_options);
  HERITAGE_TRY(logger);

  // Workers simulate; this thread writes in enrollment order.
  std::vector<char> ready(work.size(), 0);
  std::mutex mutex;
  std::condition_variable cv;
  std::atomic<size_t> next{0};
  std::atomic<bool> cancel{false};
  // At most `window` participants are simulated ahead of the writer, which
  // bounds the memory their telemetry holds.
  size_t written = 0;
  const size_t window = 2 * static_cast<size_t>(std::max(1, options.jobs));
  auto worker = [&] {
    for (;;) {
      const size_t k = next.fetch_add(1);
      if (k >= work.size() || cancel.load()) return;
      {
        std::unique_lock<std::mutex> lock(mutex);
        cv.wait(lock, [&] { return k < written + window || cancel.load(); });
      }
      if (cancel.load()) return;
      simulate_participant(work[k], models, *protocol, *population, seed, options.record_telemetry);
      {
        std::lock_guard<std::mutex> lock(mutex);
        ready[k] = 1;
      }
      cv.notify_all();
    }
  };
  std::vector<std::thread> threads;
  const int jobs = std::min<int>(options.jobs, std::max<int>(1, static_cast<int>(work.size())));
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);

  Writer writer(*db, *protocol, **logger, channels, report);
  Status status;
  for (size_t k = 0; k < work.size() && status.ok(); ++k) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      cv.wait(lock, [&] { return ready[k] != 0; });
    }
    status = writer.write(work[k]);
    std::vector<TaskResult>().swap(work[k].tasks);  // free the telemetry once written
    {
      std::lock_guard<std::mutex> lock(mutex);
      written = k + 1;
      if (!status.ok()) cancel = true;
    }
    cv.notify_all();
    if (options.progress) options.progress(static_cast<int>(k + 1), static_cast<int>(work.size()));
  }
  for (auto& t : threads) t.join();
  const Status stopped = (*logger)->stop();
  HERITAGE_TRY(status);
  HERITAGE_TRY(stopped);
  if (channels.events_dropped() || channels.samples_dropped())
    log.warning("the logger's rings dropped " + std::to_string(channels.events_dropped()) + " events and " +
                std::to_string(channels.samples_dropped()) + " samples (stored with the data)");
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return report;
}

}  // namespace heritage::study::participants
