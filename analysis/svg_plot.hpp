// An SVG interaction plot: cell means with 95 % CI error bars, the x axis
// one factor (the within factor, e.g. material), one line per level of the
// other (the arm), labelled axes and a legend. Standalone SVG 1.1 text.
#pragma once

#include <ostream>
#include <string>

#include "analysis/descriptives.hpp"
#include "common/result.hpp"

namespace heritage::analysis {

struct PlotSpec {
  std::string title;
  std::string y_label;       // e.g. "tct_s [s]"
  double width_px = 640.0;
  double height_px = 420.0;
};

// Needs descriptives over exactly two factors: the first is drawn as lines
// (traces), the second along the x axis. Bad input otherwise.
common::Status write_interaction_svg(std::ostream& os, const Descriptives& d, const PlotSpec& spec);

}  // namespace heritage::analysis
