// PeriodStats: the servo loop's timing record, a fixed histogram of wake-up
// lateness (actual wake time minus the absolute deadline) in 1 us bins, plus
// overruns and missed ticks. record() is O(1) and allocation-free so the
// servo thread can call it every tick; percentiles are computed afterwards.
#pragma once

#include <array>
#include <cstdint>

namespace heritage::engine::haptics {

class PeriodStats {
 public:
  static constexpr int kBins = 2000;  // 0..1999 us; later wake-ups go to the last bin

  void record(std::int64_t lateness_ns) noexcept {
    if (lateness_ns < 0) lateness_ns = 0;
    const std::int64_t bin = lateness_ns / 1000;
    ++bins_[static_cast<std::size_t>(bin < kBins ? bin : kBins - 1)];
    if (lateness_ns > max_ns_) max_ns_ = lateness_ns;
    sum_ns_ += static_cast<double>(lateness_ns);
    ++count_;
  }
  void record_overrun() noexcept { ++overruns_; }
  // Adds another record (e.g. of an interleaved block of the same loop).
  void merge(const PeriodStats& other) noexcept {
    for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += other.bins_[i];
    if (other.max_ns_ > max_ns_) max_ns_ = other.max_ns_;
    sum_ns_ += other.sum_ns_;
    count_ += other.count_;
    overruns_ += other.overruns_;
    missed_ += other.missed_;
  }
  void record_missed(std::uint64_t ticks) noexcept { missed_ += ticks; }

  std::uint64_t count() const noexcept { return count_; }
  std::uint64_t overruns() const noexcept { return overruns_; }  // the tick body ended after the next deadline
  std::uint64_t missed() const noexcept { return missed_; }      // whole periods skipped
  double max_us() const noexcept { return static_cast<double>(max_ns_) / 1000.0; }
  double mean_us() const noexcept { return count_ ? sum_ns_ / static_cast<double>(count_) / 1000.0 : 0.0; }
  // The q-quantile of lateness [us], to the 1 us bin (upper edge); 0 when empty.
  double quantile_us(double q) const noexcept {
    if (count_ == 0) return 0.0;
    const double want = q * static_cast<double>(count_);
    double seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += static_cast<double>(bins_[static_cast<std::size_t>(i)]);
      if (seen >= want) return i + 1.0 < max_us() ? i + 1.0 : max_us();
    }
    return max_us();
  }
  const std::array<std::uint64_t, kBins>& histogram() const noexcept { return bins_; }

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::int64_t max_ns_ = 0;
  double sum_ns_ = 0.0;
  std::uint64_t count_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t missed_ = 0;
};

}  // namespace heritage::engine::haptics
