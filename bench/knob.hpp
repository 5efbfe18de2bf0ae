// Reports one setting of an accuracy knob in the naming `heritage bench
// report` reads (study/benchreport/knob_label.hpp): the counter "error" and
// the label "knob=...; value=...; default=yes|no; error_unit=...". The
// benchmark's real time per iteration is the setting's cost.
#pragma once

#include <benchmark/benchmark.h>

#include <string>

#include "study/benchreport/knob_label.hpp"

namespace heritage::bench {

inline void report_knob(benchmark::State& state, const study::benchreport::KnobLabel& label, double error) {
  state.counters[study::benchreport::kErrorCounter] = error;
  state.SetLabel(study::benchreport::format_knob_label(label));
}

}  // namespace heritage::bench
