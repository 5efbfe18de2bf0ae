#include "analysis/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace heritage::analysis {

namespace {

std::string xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string n2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::fabs(v) < step * 1e-9 ? 0.0 : v);
  return buf;
}

double nice_step(double range) {
  const double raw = range / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10.0 * mag;
}

}  // namespace

common::Status write_interaction_svg(std::ostream& os, const Descriptives& d, const PlotSpec& spec) {
  if (d.factors.size() != 2)
    return common::bad_input("", "plot", "an interaction plot needs exactly two factors, got " + std::to_string(d.factors.size()));
  if (d.cells.empty()) return common::bad_input("", "plot", "no cells to plot");
  std::vector<std::string> traces, xs;
  auto add_unique = [](std::vector<std::string>& v, const std::string& s) {
    if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
  };
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& c : d.cells) {
    add_unique(traces, c.levels[0]);
    add_unique(xs, c.levels[1]);
    const double l = std::isfinite(c.ci_low) ? c.ci_low : c.mean;
    const double h = std::isfinite(c.ci_high) ? c.ci_high : c.mean;
    lo = std::min(lo, l);
    hi = std::max(hi, h);
  }
  if (!(hi > lo)) {
    lo -= 1.0;
    hi += 1.0;
  }
  const double step = nice_step(hi - lo);
  const double y0 = std::floor(lo / step) * step, y1 = std::ceil(hi / step) * step;

  const double W = spec.width_px, H = spec.height_px;
  const double left = 80, right = 160, top = 50, bottom = 70;
  const double pw = W - left - right, ph = H - top - bottom;
  auto X = [&](size_t i) { return left + pw * (static_cast<double>(i) + 0.5) / static_cast<double>(xs.size()); };
  auto Y = [&](double v) { return top + ph * (1.0 - (v - y0) / (y1 - y0)); };
  static const char* colours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02"};

  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << n2(W) << "\" height=\"" << n2(H)
     << "\" viewBox=\"0 0 " << n2(W) << ' ' << n2(H) << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
     << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!spec.title.empty())
    os << "<text x=\"" << n2(left + pw / 2) << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" << xml(spec.title)
       << "</text>\n";
  // Axes and ticks.
  os << "<g stroke=\"black\" fill=\"none\"><line x1=\"" << n2(left) << "\" y1=\"" << n2(top) << "\" x2=\"" << n2(left)
     << "\" y2=\"" << n2(top + ph) << "\"/><line x1=\"" << n2(left) << "\" y1=\"" << n2(top + ph) << "\" x2=\""
     << n2(left + pw) << "\" y2=\"" << n2(top + ph) << "\"/></g>\n";
  for (double v = y0; v <= y1 + step * 1e-9; v += step) {
    os << "<line x1=\"" << n2(left - 5) << "\" y1=\"" << n2(Y(v)) << "\" x2=\"" << n2(left) << "\" y2=\"" << n2(Y(v))
       << "\" stroke=\"black\"/><text x=\"" << n2(left - 8) << "\" y=\"" << n2(Y(v) + 4)
       << "\" text-anchor=\"end\">" << tick_label(v, step) << "</text>\n";
  }
  for (size_t i = 0; i < xs.size(); ++i)
    os << "<line x1=\"" << n2(X(i)) << "\" y1=\"" << n2(top + ph) << "\" x2=\"" << n2(X(i)) << "\" y2=\""
       << n2(top + ph + 5) << "\" stroke=\"black\"/><text x=\"" << n2(X(i)) << "\" y=\"" << n2(top + ph + 20)
       << "\" text-anchor=\"middle\">" << xml(xs[i]) << "</text>\n";
  os << "<text x=\"" << n2(left + pw / 2) << "\" y=\"" << n2(H - 20) << "\" text-anchor=\"middle\">"
     << xml(d.factors[1]) << "</text>\n"
     << "<text x=\"20\" y=\"" << n2(top + ph / 2) << "\" text-anchor=\"middle\" transform=\"rotate(-90 20 "
     << n2(top + ph / 2) << ")\">" << xml(spec.y_label.empty() ? "mean" : spec.y_label) << " (mean ± 95% CI)</text>\n";
  // One trace per level of the first factor, dodged so error bars do not overlap.
  for (size_t t = 0; t < traces.size(); ++t) {
    const char* colour = colours[t % 6];
    const double dodge = (static_cast<double>(t) - (static_cast<double>(traces.size()) - 1) / 2.0) * 8.0;
    std::string points;
    os << "<g class=\"trace\" stroke=\"" << colour << "\" fill=\"" << colour << "\">\n";
    for (size_t i = 0; i < xs.size(); ++i) {
      const CellSummary* c = nullptr;
      for (const auto& cell : d.cells)
        if (cell.levels[0] == traces[t] && cell.levels[1] == xs[i]) c = &cell;
      if (!c) continue;
      const double x = X(i) + dodge;
      points += n2(x) + "," + n2(Y(c->mean)) + " ";
      if (std::isfinite(c->ci_low))
        os << "<line x1=\"" << n2(x) << "\" y1=\"" << n2(Y(c->ci_low)) << "\" x2=\"" << n2(x) << "\" y2=\""
           << n2(Y(c->ci_high)) << "\"/><line x1=\"" << n2(x - 4) << "\" y1=\"" << n2(Y(c->ci_low)) << "\" x2=\""
           << n2(x + 4) << "\" y2=\"" << n2(Y(c->ci_low)) << "\"/><line x1=\"" << n2(x - 4) << "\" y1=\""
           << n2(Y(c->ci_high)) << "\" x2=\"" << n2(x + 4) << "\" y2=\"" << n2(Y(c->ci_high)) << "\"/>\n";
      os << "<circle cx=\"" << n2(x) << "\" cy=\"" << n2(Y(c->mean)) << "\" r=\"4\"><title>" << xml(traces[t]) << ", "
         << xml(xs[i]) << ": " << c->mean << "</title></circle>\n";
    }
    os << "<polyline fill=\"none\" stroke-width=\"2\" points=\"" << points << "\"/>\n</g>\n";
    const double ly = top + 20.0 * static_cast<double>(t) + 10.0;
    os << "<line x1=\"" << n2(left + pw + 20) << "\" y1=\"" << n2(ly) << "\" x2=\"" << n2(left + pw + 45) << "\" y2=\""
       << n2(ly) << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/><text x=\"" << n2(left + pw + 50) << "\" y=\""
       << n2(ly + 4) << "\">" << xml(traces[t]) << "</text>\n";
  }
  os << "<text x=\"" << n2(left + pw + 20) << "\" y=\"" << n2(top - 6) << "\">" << xml(d.factors[0]) << "</text>\n"
     << "</svg>\n";
  return {};
}

namespace {

void svg_begin(std::ostream& os, double W, double H, const std::string& title, double title_x) {
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << n2(W) << "\" height=\"" << n2(H)
     << "\" viewBox=\"0 0 " << n2(W) << ' ' << n2(H) << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
     << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!title.empty())
    os << "<text x=\"" << n2(title_x) << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" << xml(title) << "</text>\n";
}

struct Range {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // Widened to whole ticks.
  Range nice() const {
    Range r = *this;
    if (!(r.hi > r.lo)) {
      r.lo -= 1.0;
      r.hi += 1.0;
    }
    const double step = nice_step(r.hi - r.lo);
    return {std::floor(r.lo / step) * step, std::ceil(r.hi / step) * step};
  }
};

// The frame of a plot area: axes, ticks and labels, in class "axes".
struct Frame {
  double left, top, pw, ph;
  Range x, y;
  double X(double v) const { return left + pw * (v - x.lo) / (x.hi - x.lo); }
  double Y(double v) const { return top + ph * (1.0 - (v - y.lo) / (y.hi - y.lo)); }
  void draw(std::ostream& os, const std::string& x_label, const std::string& y_label, double H) const {
    os << "<g class=\"axes\" stroke=\"black\" fill=\"none\"><line class=\"axis x\" x1=\"" << n2(left) << "\" y1=\""
       << n2(top + ph) << "\" x2=\"" << n2(left + pw) << "\" y2=\"" << n2(top + ph) << "\"/><line class=\"axis y\" x1=\""
       << n2(left) << "\" y1=\"" << n2(top) << "\" x2=\"" << n2(left) << "\" y2=\"" << n2(top + ph) << "\"/></g>\n";
    const double ys = nice_step(y.hi - y.lo), xs = nice_step(x.hi - x.lo);
    os << "<g class=\"ticks\">\n";
    for (double v = y.lo; v <= y.hi + ys * 1e-9; v += ys)
      os << "<line x1=\"" << n2(left - 5) << "\" y1=\"" << n2(Y(v)) << "\" x2=\"" << n2(left) << "\" y2=\"" << n2(Y(v))
         << "\" stroke=\"black\"/><text x=\"" << n2(left - 8) << "\" y=\"" << n2(Y(v) + 4) << "\" text-anchor=\"end\">"
         << tick_label(v, ys) << "</text>\n";
    for (double v = x.lo; v <= x.hi + xs * 1e-9; v += xs)
      os << "<line x1=\"" << n2(X(v)) << "\" y1=\"" << n2(top + ph) << "\" x2=\"" << n2(X(v)) << "\" y2=\""
         << n2(top + ph + 5) << "\" stroke=\"black\"/><text x=\"" << n2(X(v)) << "\" y=\"" << n2(top + ph + 18)
         << "\" text-anchor=\"middle\">" << tick_label(v, xs) << "</text>\n";
    os << "</g>\n<text class=\"label x\" x=\"" << n2(left + pw / 2) << "\" y=\"" << n2(H - 14)
       << "\" text-anchor=\"middle\">" << xml(x_label) << "</text>\n"
       << "<text class=\"label y\" x=\"18\" y=\"" << n2(top + ph / 2) << "\" text-anchor=\"middle\" transform=\"rotate(-90 18 "
       << n2(top + ph / 2) << ")\">" << xml(y_label) << "</text>\n";
  }
};

const char* span_colour(std::size_t kind_index) {
  static const char* colours[] = {"#fdd49e", "#fc8d59", "#9ecae1", "#c7e9c0", "#dadaeb"};
  return colours[kind_index % 5];
}

}  // namespace

common::Status write_xy_svg(std::ostream& os, const XyPlot& plot) {
  Range xr, yr;
  for (const auto& s : plot.series)
    for (const auto& [x, y] : s.points)
      if (std::isfinite(x) && std::isfinite(y)) {
        xr.add(x);
        yr.add(y);
      }
  if (!(xr.hi >= xr.lo)) return common::bad_input("", "plot", "'" + plot.title + "' has no finite point to plot");
  for (const auto& m : plot.horizontal) yr.add(m.at);
  // The legend right of the plot: 170 px, widened (the picture with it) to
  // its longest entry so that no name is cut off. 7 px per character is a
  // generous average for a 12 px sans-serif.
  std::size_t longest = 0;
  for (const auto& s : plot.series) longest = std::max(longest, s.name.size());
  for (const auto& sp : plot.spans) longest = std::max(longest, sp.kind.size());
  const double legend_px = std::max(170.0, 46.0 + 7.0 * static_cast<double>(longest) + 12.0);
  const double W = plot.width_px - 170 + legend_px, H = plot.height_px;
  const Frame f{80, 46, plot.width_px - 80 - 170, H - 46 - 56, xr.nice(), yr.nice()};
  svg_begin(os, W, H, plot.title, f.left + f.pw / 2);
  std::vector<std::string> kinds;
  for (const auto& sp : plot.spans)
    if (std::find(kinds.begin(), kinds.end(), sp.kind) == kinds.end()) kinds.push_back(sp.kind);
  auto kind_index = [&](const std::string& k) {
    return static_cast<std::size_t>(std::find(kinds.begin(), kinds.end(), k) - kinds.begin());
  };
  auto clamp_x = [&](double v) { return std::clamp(v, f.x.lo, f.x.hi); };
  for (const auto& sp : plot.spans) {
    const double x0 = f.X(clamp_x(sp.x0)), x1 = f.X(clamp_x(sp.x1));
    os << "<rect class=\"span " << xml(sp.kind) << "\" x=\"" << n2(x0) << "\" y=\"" << n2(f.top) << "\" width=\""
       << n2(std::max(x1 - x0, 0.5)) << "\" height=\"" << n2(f.ph) << "\" fill=\"" << span_colour(kind_index(sp.kind))
       << "\" fill-opacity=\"0.6\"/>\n";
  }
  f.draw(os, plot.x_label, plot.y_label, H);
  for (const auto& m : plot.vertical)
    os << "<line class=\"vmark\" x1=\"" << n2(f.X(clamp_x(m.at))) << "\" y1=\"" << n2(f.top) << "\" x2=\""
       << n2(f.X(clamp_x(m.at))) << "\" y2=\"" << n2(f.top + f.ph) << "\" stroke=\"#555\" stroke-dasharray=\"2,3\"><title>"
       << xml(m.label) << "</title></line>\n";
  for (const auto& m : plot.horizontal)
    os << "<line class=\"hmark\" x1=\"" << n2(f.left) << "\" y1=\"" << n2(f.Y(m.at)) << "\" x2=\"" << n2(f.left + f.pw)
       << "\" y2=\"" << n2(f.Y(m.at)) << "\" stroke=\"#888\" stroke-dasharray=\"6,4\"/><text x=\"" << n2(f.left + f.pw - 4)
       << "\" y=\"" << n2(f.Y(m.at) - 4) << "\" text-anchor=\"end\" fill=\"#555\">" << xml(m.label) << "</text>\n";
  static const char* colours[] = {"#1b4f9c", "#d95f02", "#1b9e77", "#7570b3", "#e7298a"};
  double ly = f.top + 10;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const auto& s = plot.series[i];
    std::string points;
    std::size_t n = 0;
    for (const auto& [x, y] : s.points)
      if (std::isfinite(x) && std::isfinite(y)) {
        points += n2(f.X(x)) + "," + n2(f.Y(y)) + " ";
        ++n;
      }
    os << "<polyline class=\"series\" data-name=\"" << xml(s.name) << "\" data-points=\"" << n << "\" fill=\"none\" stroke=\""
       << colours[i % 5] << "\" stroke-width=\"" << (s.dashed ? "2" : "1.5") << "\"" << (s.dashed ? " stroke-dasharray=\"7,4\"" : "")
       << " points=\"" << points << "\"/>\n";
    if (s.markers)
      for (const auto& [x, y] : s.points)
        if (std::isfinite(x) && std::isfinite(y))
          os << "<circle class=\"point\" cx=\"" << n2(f.X(x)) << "\" cy=\"" << n2(f.Y(y)) << "\" r=\"3\" fill=\"" << colours[i % 5] << "\"/>\n";
    os << "<line x1=\"" << n2(f.left + f.pw + 16) << "\" y1=\"" << n2(ly) << "\" x2=\"" << n2(f.left + f.pw + 40) << "\" y2=\""
       << n2(ly) << "\" stroke=\"" << colours[i % 5] << "\" stroke-width=\"2\"" << (s.dashed ? " stroke-dasharray=\"7,4\"" : "")
       << "/><text x=\"" << n2(f.left + f.pw + 46) << "\" y=\"" << n2(ly + 4) << "\">" << xml(s.name) << "</text>\n";
    ly += 20;
  }
  for (const auto& k : kinds) {
    os << "<rect x=\"" << n2(f.left + f.pw + 16) << "\" y=\"" << n2(ly - 7) << "\" width=\"24\" height=\"12\" fill=\""
       << span_colour(kind_index(k)) << "\"/><text x=\"" << n2(f.left + f.pw + 46) << "\" y=\"" << n2(ly + 4) << "\">"
       << xml(k) << "</text>\n";
    ly += 20;
  }
  os << "</svg>\n";
  return {};
}

common::Status write_heatmap_svg(std::ostream& os, const HeatmapPlot& plot) {
  if (plot.columns <= 0 || plot.rows <= 0 ||
      plot.values.size() != static_cast<std::size_t>(plot.columns) * static_cast<std::size_t>(plot.rows))
    return common::bad_input("", "plot", "'" + plot.title + "' needs columns x rows values");
  Range vr;
  for (double v : plot.values) vr.add(v);
  if (!(vr.hi > vr.lo)) vr = {vr.lo > -HUGE_VAL ? vr.lo : 0.0, (vr.lo > -HUGE_VAL ? vr.lo : 0.0) + 1.0};
  const double W = plot.width_px, H = plot.height_px;
  const Frame f{80, 46, W - 80 - 130, H - 46 - 56, {plot.x_min, plot.x_max}, {plot.y_min, plot.y_max}};
  svg_begin(os, W, H, plot.title, f.left + f.pw / 2);
  // Viridis-like ramp, 5 stops.
  auto colour = [&](double v) {
    static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    const double u = std::clamp((v - vr.lo) / (vr.hi - vr.lo), 0.0, 1.0) * 4.0;
    const int k = std::min(3, static_cast<int>(u));
    const double w = u - k;
    char buf[16];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(stops[k][0] + w * (stops[k + 1][0] - stops[k][0])),
                  static_cast<int>(stops[k][1] + w * (stops[k + 1][1] - stops[k][1])),
                  static_cast<int>(stops[k][2] + w * (stops[k + 1][2] - stops[k][2])));
    return std::string(buf);
  };
  const double cw = f.pw / plot.columns, ch = f.ph / plot.rows;
  os << "<g class=\"cells\" shape-rendering=\"crispEdges\">\n";
  for (int r = 0; r < plot.rows; ++r)
    for (int c = 0; c < plot.columns; ++c)
      os << "<rect class=\"cell\" x=\"" << n2(f.left + c * cw) << "\" y=\"" << n2(f.top + f.ph - (r + 1) * ch) << "\" width=\""
         << n2(cw + 0.3) << "\" height=\"" << n2(ch + 0.3) << "\" fill=\""
         << colour(plot.values[static_cast<std::size_t>(r) * static_cast<std::size_t>(plot.columns) + static_cast<std::size_t>(c)])
         << "\"/>\n";
  os << "</g>\n";
  f.draw(os, plot.x_label, plot.y_label, H);
  const double bx = f.left + f.pw + 24, bw = 16;
  os << "<g class=\"colourbar\">\n";
  for (int i = 0; i < 50; ++i) {
    const double v = vr.lo + (vr.hi - vr.lo) * (i + 0.5) / 50.0;
    os << "<rect x=\"" << n2(bx) << "\" y=\"" << n2(f.top + f.ph * (1.0 - (i + 1) / 50.0)) << "\" width=\"" << n2(bw)
       << "\" height=\"" << n2(f.ph / 50.0 + 0.3) << "\" fill=\"" << colour(v) << "\"/>\n";
  }
  const double step = nice_step(vr.hi - vr.lo);
  for (double v = std::ceil(vr.lo / step) * step; v <= vr.hi + step * 1e-9; v += step) {
    const double y = f.top + f.ph * (1.0 - (v - vr.lo) / (vr.hi - vr.lo));
    os << "<text x=\"" << n2(bx + bw + 4) << "\" y=\"" << n2(y + 4) << "\">" << tick_label(v, step) << "</text>\n";
  }
  os << "</g>\n<text x=\"" << n2(bx) << "\" y=\"" << n2(f.top - 8) << "\">" << xml(plot.value_label) << "</text>\n</svg>\n";
  return {};
}

}  // namespace heritage::analysis
