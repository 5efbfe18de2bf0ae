#include "common/clock.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>

namespace heritage::common {

std::string format_utc(std::chrono::system_clock::time_point t) {
  using namespace std::chrono;
  const auto ms = duration_cast<milliseconds>(t.time_since_epoch()).count();
  const std::time_t secs = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms % 1000));
  return buf;
}

std::string virtual_utc(double seconds_since_epoch_2000) {
  using namespace std::chrono;
  const auto epoch_2000 = system_clock::time_point(seconds(946684800));
  return format_utc(epoch_2000 + milliseconds(static_cast<long long>(std::llround(seconds_since_epoch_2000 * 1000.0))));
}

}  // namespace heritage::common
