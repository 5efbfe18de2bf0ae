// SVG plots, standalone SVG 1.1 text:
//   write_interaction_svg  cell means with 95 % CI error bars, the x axis one
//                          factor (the within factor, e.g. material), one line
//                          per level of the other (the arm), and a legend;
//   write_xy_svg           numeric x-y traces (one polyline each), shaded
//                          x spans (e.g. the phases of a puncture), vertical and
//                          horizontal reference lines;
//   write_heatmap_svg      a grid of values as coloured cells with a colour bar.
// Every plot has labelled axes with ticks. Marks carry classes for scripts
// and tests: g.axes, polyline.series, circle.point, rect.span.<kind>,
// line.vmark, line.hmark, rect.cell.
#pragma once

#include <ostream>
#include <string>
#include <utility>
#include <vector>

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

struct XySeries {
  std::string name;                               // legend text
  std::vector<std::pair<double, double>> points;  // (x, y), drawn in order
  bool dashed = false;                            // a model curve rather than data
  bool markers = false;                           // a dot at each point (circle.point)
};
struct XySpan {  // a shaded x interval
  double x0 = 0, x1 = 0;
  std::string kind;  // a class name (letters, digits, '_'), also the legend text
};
struct XyMark {  // a reference line: vertical at x, or horizontal at y
  double at = 0;
  std::string label;
};
struct XyPlot {
  std::string title, x_label, y_label;
  std::vector<XySeries> series;
  std::vector<XySpan> spans;
  std::vector<XyMark> vertical, horizontal;
  double width_px = 760.0;
  double height_px = 440.0;
};
// Bad input when there is no finite point to plot.
common::Status write_xy_svg(std::ostream& os, const XyPlot& plot);

struct HeatmapPlot {
  std::string title, x_label, y_label, value_label;
  int columns = 0, rows = 0;
  std::vector<double> values;  // row-major, row 0 drawn at the bottom
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;  // what the axes show
  double width_px = 760.0;
  double height_px = 420.0;
};
// Bad input when values does not hold columns x rows numbers.
common::Status write_heatmap_svg(std::ostream& os, const HeatmapPlot& plot);

}  // namespace heritage::analysis
