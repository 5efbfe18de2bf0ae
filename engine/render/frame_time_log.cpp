#include "engine/render/frame_time_log.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace heritage::render {

FrameTimeLog::FrameTimeLog(std::size_t capacity_frames) : capacity_(capacity_frames) { rows_.reserve(capacity_); }

void FrameTimeLog::record(const FrameTimeRow& row) {
  if (rows_.size() >= capacity_) {
    ++dropped_;
    return;
  }
  rows_.push_back(row);
}

void FrameTimeLog::record_present(std::chrono::steady_clock::time_point now, std::optional<double> gpu_pass_ms) {
  if (presents_ > 0) {
    const double interval_ms = std::chrono::duration<double, std::milli>(now - last_present_).count();
    record({presents_ - 1, interval_ms, gpu_pass_ms.value_or(-1.0)});
  }
  last_present_ = now;
  ++presents_;
}

namespace {
double quantile(const std::vector<FrameTimeRow>& rows, double q) {
  if (rows.empty()) return 0.0;
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r.frame_interval_ms);
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  return v[i];
}
}  // namespace

double FrameTimeLog::median_interval_ms() const { return quantile(rows_, 0.5); }
double FrameTimeLog::p99_interval_ms() const { return quantile(rows_, 0.99); }

common::Status FrameTimeLog::write_csv(const std::string& path) const {
  std::ofstream out(path);
  if (!out) return common::failure(path, "", "cannot open for writing");
  out << "frame,frame_interval_ms,gpu_pass_ms\n";
  for (const auto& r : rows_) out << r.frame << ',' << r.frame_interval_ms << ',' << r.gpu_pass_ms << '\n';
  if (!out) return common::failure(path, "", "write failed");
  return {};
}

}  // namespace heritage::render
