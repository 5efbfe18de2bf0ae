// The live session's timing, measured on `heritage session run` itself (the
// participant window, the servo thread, the logger; --no-console) for each
// arm and each task as the first trial: the app's own --measure figures over
// HERITAGE_SESSION_SECONDS (default 8) seconds of a trial in which the
// participant does nothing. The knob is --no-render (the participant view
// not drawn): the servo loop's lateness with rendering on against off shows
// whether drawing disturbs the haptic loop.
//
// Runs under X (xvfb-run or a desktop) with xdotool, which presses Enter on
// the task instructions. Counters (from the app's JSON):
//   frame_ms_p50/p99             participant-window frame time
//   latency_ms_p50/p99           engine snapshot published -> frame displayed
//   servo_late_us_p50/p99/max    servo tick lateness against its absolute deadline
//   servo_overruns, realtime     ticks later than one period; SCHED_FIFO granted
//   software_rasterizer          1 when the GL renderer is llvmpipe (CPU)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace heritage::bench {
namespace {

namespace fs = std::filesystem;

std::string run_output(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    ::pclose(p);
  }
  return out;
}

std::string word_after(const std::string& text, const std::string& prefix, std::size_t from = 0) {
  const auto at = text.find(prefix, from);
  if (at == std::string::npos) return "";
  const auto begin = at + prefix.size();
  return text.substr(begin, text.find_first_of(" ,\t\n", begin) - begin);
}

// One study with a participant per (arm, first task), created once.
struct Study {
  fs::path dir, db;
  std::map<std::string, std::string> code;  // "visual_only/ceramic" -> participant code
  std::string error;
};

const Study& study() {
  static const Study s = [] {
    Study st;
    st.dir = fs::temp_directory_path() / ("heritage-bench-session-" + std::to_string(::getpid()));
    fs::remove_all(st.dir);
    fs::create_directories(st.dir);
    st.db = st.dir / "study.db";
    const std::string bin = HERITAGE_BIN;
    run_output(bin + " study init --protocol " HERITAGE_SOURCE_DIR "/protocols/session-test.json --db " + st.db.string() +
               " 2>&1");
    for (int i = 0; i < 8 && st.code.size() < 4; ++i) {
      const std::string e = run_output(bin + " study enroll --gender F --db " + st.db.string() + " 2>&1");
      const std::string key = word_after(e, "arm: mode=") + "/" + word_after(e, "order: ");
      if (!st.code.count(key)) st.code[key] = word_after(e, "participant ");
    }
    if (st.code.size() < 4) st.error = "could not enroll one participant per arm and first task";
    return st;
  }();
  return s;
}

// Runs one session for `seconds`, pressing Enter on the instructions; the
// app's --measure JSON, or empty with `why`.
nlohmann::json measure_session(const std::string& code, bool render, double seconds, std::string& why) {
  const Study& st = study();
  const fs::path out = st.dir / ("measure-" + code + (render ? "-r" : "-n") + ".json");
  fs::remove(out);
  const std::string command = std::string(HERITAGE_BIN) + " session run --db " + st.db.string() + " --participant " +
                              code + " --size 960x720 --no-console --measure " + out.string() + " --measure-seconds " +
                              std::to_string(seconds) + (render ? "" : " --no-render") + " 2>&1";
  FILE* app = ::popen(command.c_str(), "r");
  if (!app) {
    why = "could not start heritage";
    return {};
  }
  std::string log;
  char buf[4096];
  bool pressed = false;
  while (std::fgets(buf, sizeof buf, app)) {
    log += buf;
    if (!pressed && std::string(buf).find("heritage session: instructions") != std::string::npos) {
      pressed = true;
      std::system(
          "xdotool search --sync --name 'Heritage - participant' windowfocus --sync mousemove --window %1 240 360 "
          "keydown Return sleep 0.15 keyup Return >/dev/null 2>&1");
    }
  }
  ::pclose(app);
  std::ifstream in(out);
  if (!in) {
    why = "no measurements from the session: " + log.substr(log.size() > 300 ? log.size() - 300 : 0);
    return {};
  }
  return nlohmann::json::parse(in);
}

// first: the task of the first trial ("ceramic" or "embroidery", the within levels' order).
void BM_Session(benchmark::State& state, const std::string& arm, const std::string& first, bool render) {
  if (!std::getenv("DISPLAY")) {
    state.SkipWithError("no X display: run under xvfb-run");
    return;
  }
  const Study& st = study();
  if (!st.error.empty()) {
    state.SkipWithError(st.error.c_str());
    return;
  }
  const char* env = std::getenv("HERITAGE_SESSION_SECONDS");
  const double seconds = env ? std::atof(env) : 8.0;
  nlohmann::json j;
  for (auto _ : state) {
    std::string why;
    j = measure_session(st.code.at(arm + "/" + first), render, seconds, why);
    if (j.is_null()) {
      state.SkipWithError(why.c_str());
      return;
    }
    state.SetIterationTime(seconds);
  }
  if (render) {
    const auto& tasks = j.at("tasks");
    for (const auto& [name, t] : tasks.items()) {
      state.counters["frames"] = t.at("frames").get<double>();
      state.counters["frame_ms_p50"] = t.at("frame_ms_p50").get<double>();
      state.counters["frame_ms_p99"] = t.at("frame_ms_p99").get<double>();
      state.counters["latency_ms_p50"] = t.at("snapshot_to_display_ms_p50").get<double>();
      state.counters["latency_ms_p99"] = t.at("snapshot_to_display_ms_p99").get<double>();
    }
  }
  if (j.contains("servo")) {
    const auto& s = j.at("servo");
    state.counters["servo_late_us_p50"] = s.at("lateness_us_p50").get<double>();
    state.counters["servo_late_us_p99"] = s.at("lateness_us_p99").get<double>();
    state.counters["servo_late_us_max"] = s.at("lateness_us_max").get<double>();
    state.counters["servo_overruns"] = s.at("overruns").get<double>();
    state.counters["realtime"] = s.at("realtime").get<bool>() ? 1 : 0;
  }
  state.counters["software_rasterizer"] = j.value("software_rasterizer", false) ? 1 : 0;
  state.SetLabel(arm + " " + first + " first" + (render ? " rendering" : " not rendering") + " " + j.value("gl_renderer", ""));
}

void register_all() {
  for (const char* arm : {"visual_only", "multimodal"})
    for (const char* first : {"ceramic", "embroidery"})
      for (bool render : {true, false}) {
        const std::string name = std::string("BM_Session/") + arm + "/" + first + (render ? "/render" : "/no_render");
        benchmark::RegisterBenchmark(name.c_str(), [arm, first, render](benchmark::State& s) {
          BM_Session(s, arm, first, render);
        })->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
      }
}

const bool registered = (register_all(), true);

}  // namespace
}  // namespace heritage::bench
