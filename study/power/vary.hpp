// `--vary NAME=v1,v2,...`: a numeric field of the protocol document, named
// by its dotted path, set to each value in turn. A path that ends at an
// object with a "mean" (a population trait, {"mean", "sd"}) sets the mean.
// The field must be in the protocol file: a trait it leaves at its default
// is added to the file first, with its SD, to be varied.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "common/result.hpp"

namespace heritage::study::power {

// Bad input naming --vary when `name` is not a numeric field of `document`.
common::Status check_vary_name(const nlohmann::json& document, const std::string& name);

// `document` with the field set to `value` (check_vary_name first).
nlohmann::json with_value(nlohmann::json document, const std::string& name, double value);

}  // namespace heritage::study::power
