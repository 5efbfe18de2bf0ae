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

}  // namespace heritage::analysis
