// Typed, strict reading of a JSON document with nlohmann-json, where every
// error names the file and the JSON pointer of the bad field
// ("protocols/x.json:/design/target_n: must be an integer >= 1").
// A JsonObject refuses keys it was not asked about, so a misspelt key is an
// error rather than a silently ignored default. Used by the protocol, scene
// and population readers.
//
// Physical quantities: quantity() reads a number under its SI key
// ("stiffness_N_per_m") or under the seed's unit spelling of it
// ("stiffness_N_per_mm"), converting to SI here and nowhere else; the
// spellings are derived from the SI key's unit suffix (seed_unit_key()).
// When a reader is given a KeyAliases map, it records which key the file
// used for each SI pointer, so that later range checks name the key the
// user wrote.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/result.hpp"

namespace heritage::common {

using KeyAliases = std::map<std::string, std::string>;  // SI JSON pointer -> pointer the file used

// A key under which a quantity may also be given, and the factor to SI.
struct KeySpelling {
  std::string key;
  double to_si = 1.0;
};

// The seed-unit spelling of an SI key and its factor to SI: "_m" -> "_mm"
// (1e-3), "_m_per_s" -> "_mm_per_s" (1e-3), "_N_per_m" -> "_N_per_mm" (1e3),
// "_Ns_per_m" -> "_Ns_per_mm" (1e3). Nullopt for keys without such a unit.
std::optional<KeySpelling> seed_unit_key(const std::string& si_key);

class JsonObject {
 public:
  // `value` must outlive the reader. `pointer` is value's JSON pointer ("" for the root).
  // `aliases`, if given, must outlive the reader; child readers share it.
  JsonObject(const nlohmann::json& value, std::string file, std::string pointer, KeyAliases* aliases = nullptr)
      : value_(value), file_(std::move(file)), pointer_(std::move(pointer)), aliases_(aliases) {}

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

  // A finite number under si_key, its seed-unit spelling, or one of
  // `synonyms` (older names of the same quantity, each with its factor to
  // SI), converted to SI into `out`; at most one of them. Absent: `out`
  // keeps its value. Ranges are the caller's validation's business.
  Status quantity(const std::string& si_key, double& out, std::initializer_list<KeySpelling> synonyms = {});
  // The same for an array of exactly `n` numbers (a position, a colour).
  Status quantity_array(const std::string& si_key, double* out, size_t n);
  // Whether any spelling of the quantity is present.
  bool has_quantity(const std::string& si_key, std::initializer_list<KeySpelling> synonyms = {}) const;
  // The pointer of the key the file used for si_key (si_key's own if none was read).
  std::string used_pointer(const std::string& si_key) const;
  // Marks a key as known without reading it ("$schema").
  void ignore(const std::string& key) { seen_.insert(key); }
  const nlohmann::json& value() const { return value_; }

  // Fails on any key that no accessor above has asked for.
  Status no_unknown_keys() const;

  Error error_at(const std::string& key, std::string reason) const {
    return bad_input(file_, key.empty() ? pointer_ : pointer_to(key), std::move(reason));
  }

  static std::string escape(const std::string& key);  // RFC 6901: ~ -> ~0, / -> ~1

 private:
  Result<const nlohmann::json*> get(const std::string& key, bool required);
  // Which spelling of si_key the object holds (nullptr: none), and its factor.
  Result<const KeySpelling*> spelling(const std::string& si_key, std::initializer_list<KeySpelling> synonyms,
                                      KeySpelling& storage);
  const nlohmann::json& value_;
  std::string file_;
  std::string pointer_;
  KeyAliases* aliases_;
  std::set<std::string> seen_;
};

}  // namespace heritage::common
