// The one naming a knob's benchmark uses so that `heritage bench report` can
// read it from Google Benchmark's JSON (--benchmark_format=json): the counter
// kErrorCounter ("error") holds the knob's error at the setting the run
// measured, and the run's label names the knob, the setting, whether it is
// the shipped default and the error's unit, as "key=value" pairs joined by
// "; ":
//   knob=fabric_grid; value=21 nodes; default=yes; error_unit=um
// An optional "series=..." pair names a second parameter held fixed over a
// sweep (e.g. series=rgba8 for the tangent map's storage format). The run's
// real time is the knob's cost. Header-only: the benchmark programs include
// it without linking the report.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace heritage::study::benchreport {

inline constexpr const char* kErrorCounter = "error";

struct KnobLabel {
  std::string knob{};      // the report's knob id (letters, digits, '_')
  std::string series{};    // empty: the knob has one series
  std::string value{};     // the setting, as the table shows it ("21 nodes")
  bool is_default = false; // the shipped default
  std::string error_unit{};  // "um", "N", "relative", ...
};

inline std::string format_knob_label(const KnobLabel& k) {
  std::string s = "knob=" + k.knob;
  if (!k.series.empty()) s += "; series=" + k.series;
  s += "; value=" + k.value + "; default=" + (k.is_default ? "yes" : "no") + "; error_unit=" + k.error_unit;
  return s;
}

// nullopt when the label is not a knob label (no knob, value, default or
// error_unit pair, an unknown key, or a default other than yes/no).
inline std::optional<KnobLabel> parse_knob_label(std::string_view label) {
  KnobLabel k;
  bool have_default = false, have_value = false, have_unit = false;
  auto trim = [](std::string_view v) {
    while (!v.empty() && v.front() == ' ') v.remove_prefix(1);
    while (!v.empty() && v.back() == ' ') v.remove_suffix(1);
    return v;
  };
  while (!label.empty()) {
    const std::size_t end = label.find(';');
    const std::string_view pair = trim(label.substr(0, end));
    label = end == std::string_view::npos ? std::string_view{} : label.substr(end + 1);
    const std::size_t eq = pair.find('=');
    if (eq == std::string_view::npos) return std::nullopt;
    const std::string_view key = trim(pair.substr(0, eq)), value = trim(pair.substr(eq + 1));
    if (key == "knob") k.knob = value;
    else if (key == "series") k.series = value;
    else if (key == "value") { k.value = value; have_value = true; }
    else if (key == "error_unit") { k.error_unit = value; have_unit = true; }
    else if (key == "default") {
      if (value != "yes" && value != "no") return std::nullopt;
      k.is_default = value == "yes";
      have_default = true;
    } else return std::nullopt;
  }
  if (k.knob.empty() || !have_value || !have_default || !have_unit) return std::nullopt;
  return k;
}

}  // namespace heritage::study::benchreport
