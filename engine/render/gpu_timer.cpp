#include "engine/render/gpu_timer.hpp"

#include <algorithm>

#include "common/check.hpp"

namespace heritage::render {

GpuTimer::GpuTimer(std::string pass_name) : name_(std::move(pass_name)) {
  for (auto& q : queries_) q = GlTimeQuery::create();
  samples_ns_.reserve(kMaxSamples);
}

void GpuTimer::begin() {
  CHECK(!open_);
  if (pending_[static_cast<std::size_t>(next_)]) collect(true);
  glBeginQuery(GL_TIME_ELAPSED, queries_[static_cast<std::size_t>(next_)].get());
  open_ = true;
}

void GpuTimer::end() {
  CHECK(open_);
  glEndQuery(GL_TIME_ELAPSED);
  pending_[static_cast<std::size_t>(next_)] = true;
  next_ = (next_ + 1) % kRing;
  open_ = false;
}

void GpuTimer::collect(bool wait) {
  // Oldest first, so samples stay in submission order.
  for (int k = 0; k < kRing; ++k) {
    const auto i = static_cast<std::size_t>((next_ + k) % kRing);
    if (!pending_[i]) continue;
    GLint available = GL_FALSE;
    if (!wait) glGetQueryObjectiv(queries_[i].get(), GL_QUERY_RESULT_AVAILABLE, &available);
    if (!wait && available != GL_TRUE) continue;
    GLuint64 ns = 0;
    glGetQueryObjectui64v(queries_[i].get(), GL_QUERY_RESULT, &ns);
    if (samples_ns_.size() < kMaxSamples) samples_ns_.push_back(ns);
    latest_ns_ = ns;
    ++collected_;
    pending_[i] = false;
  }
}

std::optional<double> GpuTimer::median_ms() const {
  if (samples_ns_.empty()) return std::nullopt;
  std::vector<std::uint64_t> s = samples_ns_;
  std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(s.size() / 2), s.end());
  return static_cast<double>(s[s.size() / 2]) * 1e-6;
}

std::optional<double> GpuTimer::latest_ms() const {
  if (collected_ == 0) return std::nullopt;
  return static_cast<double>(latest_ns_) * 1e-6;
}

}  // namespace heritage::render
