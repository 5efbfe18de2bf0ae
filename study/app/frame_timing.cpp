#include "study/app/frame_timing.hpp"

#include <time.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace heritage::study::app {

std::int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void FrameTiming::frame_shown(const std::string* task_id, std::int64_t published_ns, std::int64_t shown_ns) {
  constexpr std::size_t kMaxFrames = 200000;
  if (task_id && published_ns > 0) {
    Task& t = tasks_[*task_id];
    if (last_swap_ns_ > 0 && t.frame_ms.size() < kMaxFrames)
      t.frame_ms.push_back(static_cast<double>(shown_ns - last_swap_ns_) * 1e-6);
    if (t.latency_ms.size() < kMaxFrames) t.latency_ms.push_back(static_cast<double>(shown_ns - published_ns) * 1e-6);
  }
  last_swap_ns_ = shown_ns;
}

FrameTiming::Medians FrameTiming::recent(const std::string& task_id) {
  const Task& t = tasks_[task_id];
  auto last = [](const std::vector<double>& v) {
    return std::vector<double>(v.end() - static_cast<std::ptrdiff_t>(std::min<std::size_t>(v.size(), 120)), v.end());
  };
  return {quantile(last(t.frame_ms), 0.5), quantile(last(t.latency_ms), 0.5)};
}

common::Status FrameTiming::write(const std::filesystem::path& path, const Context& context,
                                  const engine::haptics::ServoLoop* loop) const {
  nlohmann::ordered_json j;
  j["gl_renderer"] = context.gl_renderer;
  j["software_rasterizer"] = context.software_rasterizer;
  j["render"] = context.render;
  j["stereo_preview"] = context.stereo_preview;
  j["openxr_session"] = context.openxr_session;
  j["width_px"] = context.width_px;
  j["height_px"] = context.height_px;
  nlohmann::ordered_json tasks = nlohmann::ordered_json::object();
  for (const auto& [task, t] : tasks_) {
    tasks[task] = {{"frames", t.frame_ms.size()},
                   {"frame_ms_p50", quantile(t.frame_ms, 0.5)},
                   {"frame_ms_p99", quantile(t.frame_ms, 0.99)},
                   {"snapshot_to_display_ms_p50", quantile(t.latency_ms, 0.5)},
                   {"snapshot_to_display_ms_p99", quantile(t.latency_ms, 0.99)}};
  }
  j["tasks"] = tasks;
  if (loop) {
    const engine::haptics::PeriodStats& st = loop->stats();
    j["servo"] = {{"ticks", st.count()},
                  {"realtime", loop->realtime()},
                  {"lateness_us_p50", st.quantile_us(0.5)},
                  {"lateness_us_p99", st.quantile_us(0.99)},
                  {"lateness_us_max", st.max_us()},
                  {"overruns", st.overruns()},
                  {"missed", st.missed()},
                  {"elapsed_s", loop->elapsed_s()}};
  }
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) return common::failure(path.string(), "", "could not write the measurements");
  return {};
}

}  // namespace heritage::study::app
