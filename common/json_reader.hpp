// Typed, strict reading of a JSON document with nlohmann-json, where every
// error names the file and the JSON pointer of the bad field
// ("protocols/x.json:/design/target_n: must be an integer >= 1").
// A JsonObject refuses keys it was not asked about, so a misspelt key is an
// error rather than a silently ignored default. Used by the protocol loader;
// suitable for any JSON input file.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/result.hpp"

namespace heritage::common {

class JsonObject {
 public:
  // `value` must outlive the reader. `pointer` is value's JSON pointer ("" for the root).
  JsonObject(const nlohmann::json& value, std::string file, std::string pointer)
      : value_(value), file_(std::move(file)), pointer_(std::move(pointer)) {}

  // Non-object input is an error at this object's pointer.
  Status expect_object() const;

  bool has(const std::string& key) const { return value_.is_object() && value_.contains(key); }
  const nlohmann::json& raw(const std::string& key) const { return value_.at(key); }
  std::string pointer_to(const std::string& key) const { return pointer_ + "/" + escape(key); }
  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }

  Result<std::string> string(const std::string& key, std::optional<std::string> fallback = std::nullopt);
  // A string that must be one of `allowed`.
  Result<std::string> enumeration(const std::string& key, const std::vector<std::string>& allowed,
                                  std::optional<std::string> fallback = std::nullopt);
  Result<bool> boolean(const std::string& key, std::optional<bool> fallback = std::nullopt);
  Result<long long> integer(const std::string& key, long long min, long long max,
                            std::optional<long long> fallback = std::nullopt);
  // A finite number in [min, max]; NaN and infinities are refused.
  Result<double> number(const std::string& key, double min, double max, std::optional<double> fallback = std::nullopt);
  // A finite number in (0, max].
  Result<double> positive(const std::string& key, double max = HUGE_VAL, std::optional<double> fallback = std::nullopt);
  Result<JsonObject> object(const std::string& key);
  // An array with at least `min_size` elements; the caller reads elements via element().
  Result<const nlohmann::json*> array(const std::string& key, size_t min_size = 0);
  JsonObject element(const std::string& array_key, size_t index) const;
  Result<std::vector<std::string>> string_array(const std::string& key, size_t min_size = 1, bool unique = true);

  // Fails on any key that no accessor above has asked for.
  Status no_unknown_keys() const;

  Error error_at(const std::string& key, std::string reason) const {
    return bad_input(file_, key.empty() ? pointer_ : pointer_to(key), std::move(reason));
  }

  static std::string escape(const std::string& key);  // RFC 6901: ~ -> ~0, / -> ~1

 private:
  Result<const nlohmann::json*> get(const std::string& key, bool required);
  const nlohmann::json& value_;
  std::string file_;
  std::string pointer_;
  std::set<std::string> seen_;
};

}  // namespace heritage::common
