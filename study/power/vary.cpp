#include "study/power/vary.hpp"

#include <sstream>
#include <vector>

namespace heritage::study::power {

namespace {

std::vector<std::string> split_path(const std::string& name) {
  std::vector<std::string> parts;
  std::stringstream in(name);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  return parts;
}

// The numeric leaf of the path (or the "mean" of the object it names); null when there is none.
nlohmann::json* leaf(nlohmann::json& document, const std::string& name) {
  nlohmann::json* at = &document;
  for (const std::string& part : split_path(name)) {
    if (part.empty() || !at->is_object() || !at->contains(part)) return nullptr;
    at = &(*at)[part];
  }
  if (at->is_object() && at->contains("mean")) at = &(*at)["mean"];
  return at->is_number() ? at : nullptr;
}

}  // namespace

common::Status check_vary_name(const nlohmann::json& document, const std::string& name) {
  nlohmann::json copy = document;
  if (name.empty() || !leaf(copy, name))
    return common::bad_input("--vary", name,
                             "is not a numeric field of the protocol (a dotted path such as "
                             "simulation.population.depth_sd_mono_mm or physics.puncture.yield_force_N)");
  return {};
}

nlohmann::json with_value(nlohmann::json document, const std::string& name, double value) {
  nlohmann::json* at = leaf(document, name);
  if (at) *at = value;
  return document;
}

}  // namespace heritage::study::power
