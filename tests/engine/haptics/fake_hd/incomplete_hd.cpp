// A library that looks like libHD.so but lacks most entry points: the
// loader must name the first one missing instead of crashing.
#include "engine/haptics/detail/hd_api.hpp"

extern "C" __attribute__((visibility("default"))) heritage::engine::haptics::hd::HHD hdInitDevice(const char*) {
  return 0;
}
