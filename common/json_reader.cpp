#include "common/json_reader.hpp"

#include <algorithm>
#include <sstream>

namespace heritage::common {

namespace {
std::string type_name(const nlohmann::json& v) {
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isnan(d)) return "NaN";
  }
  return v.type_name();
}
std::string fmt(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}
}  // namespace

std::optional<KeySpelling> seed_unit_key(const std::string& si_key) {
  // Longest suffix first: "_Ns_per_m" before "_N_per_m" before "_m".
  static const struct {
    const char* si;
    const char* seed;
    double to_si;
  } kUnits[] = {{"_Ns_per_m", "_Ns_per_mm", 1e3}, {"_N_per_m", "_N_per_mm", 1e3}, {"_m_per_s", "_mm_per_s", 1e-3},
                {"_m", "_mm", 1e-3}};
  for (const auto& u : kUnits) {
    const std::string suffix = u.si;
    if (si_key.size() > suffix.size() && si_key.compare(si_key.size() - suffix.size(), suffix.size(), suffix) == 0)
      return KeySpelling{si_key.substr(0, si_key.size() - suffix.size()) + u.seed, u.to_si};
  }
  return std::nullopt;
}

std::string JsonObject::escape(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

Status JsonObject::expect_object() const {
  if (!value_.is_object()) return bad_input(file_, pointer_.empty() ? "/" : pointer_, "must be an object, not " + type_name(value_));
  return {};
}

Result<const nlohmann::json*> JsonObject::get(const std::string& key, bool required) {
  seen_.insert(key);
  if (!value_.is_object() || !value_.contains(key)) {
    if (required) return error_at(key, "is required");
    return static_cast<const nlohmann::json*>(nullptr);
  }
  return &value_.at(key);
}

Result<std::string> JsonObject::string(const std::string& key, std::optional<std::string> fallback) {
  auto v = get(key, !fallback.has_value());
  HERITAGE_TRY(v);
  if (!*v) return *fallback;
  if (!(*v)->is_string()) return error_at(key, "must be a string, not " + type_name(**v));
  std::string s = (*v)->get<std::string>();
  if (s.empty()) return error_at(key, "must not be empty");
  return s;
}

Result<std::string> JsonObject::enumeration(const std::string& key, const std::vector<std::string>& allowed,
                                            std::optional<std::string> fallback) {
  auto s = string(key, std::move(fallback));
  HERITAGE_TRY(s);
  if (std::find(allowed.begin(), allowed.end(), *s) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    return error_at(key, "'" + *s + "' is not one of: " + list);
  }
  return s;
}

Result<bool> JsonObject::boolean(const std::string& key, std::optional<bool> fallback) {
  auto v = get(key, !fallback.has_value());
  HERITAGE_TRY(v);
  if (!*v) return *fallback;
  if (!(*v)->is_boolean()) return error_at(key, "must be true or false, not " + type_name(**v));
  return (*v)->get<bool>();
}

Result<long long> JsonObject::integer(const std::string& key, long long min, long long max,
                                      std::optional<long long> fallback) {
  auto v = get(key, !fallback.has_value());
  HERITAGE_TRY(v);
  if (!*v) return *fallback;
  if (!(*v)->is_number_integer())
    return error_at(key, "must be an integer, not " + type_name(**v));
  const long long x = (*v)->get<long long>();
  if (x < min || x > max)
    return error_at(key, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], not " + std::to_string(x));
  return x;
}

Result<double> JsonObject::number(const std::string& key, double min, double max, std::optional<double> fallback) {
  auto v = get(key, !fallback.has_value());
  HERITAGE_TRY(v);
  if (!*v) return *fallback;
  if (!(*v)->is_number()) return error_at(key, "must be a number, not " + type_name(**v));
  const double x = (*v)->get<double>();
  if (!std::isfinite(x)) return error_at(key, "must be finite");
  if (x < min || x > max) return error_at(key, "must be in [" + fmt(min) + ", " + fmt(max) + "], not " + fmt(x));
  return x;
}

Result<double> JsonObject::positive(const std::string& key, double max, std::optional<double> fallback) {
  auto x = number(key, -HUGE_VAL, max, fallback);
  HERITAGE_TRY(x);
  if (!(*x > 0.0)) return error_at(key, "must be positive, not " + fmt(*x));
  return x;
}

Result<JsonObject> JsonObject::object(const std::string& key) {
  auto v = get(key, true);
  HERITAGE_TRY(v);
  JsonObject child(**v, file_, pointer_to(key), aliases_);
  HERITAGE_TRY(child.expect_object());
  return child;
}

Result<const nlohmann::json*> JsonObject::array(const std::string& key, size_t min_size) {
  auto v = get(key, true);
  HERITAGE_TRY(v);
  if (!(*v)->is_array()) return error_at(key, "must be an array, not " + type_name(**v));
  if ((*v)->size() < min_size)
    return error_at(key, "must have at least " + std::to_string(min_size) + " element" + (min_size == 1 ? "" : "s"));
  return *v;
}

JsonObject JsonObject::element(const std::string& array_key, size_t index) const {
  return JsonObject(value_.at(array_key).at(index), file_, pointer_to(array_key) + "/" + std::to_string(index), aliases_);
}

Result<std::vector<std::string>> JsonObject::string_array(const std::string& key, size_t min_size, bool unique) {
  auto a = array(key, min_size);
  HERITAGE_TRY(a);
  std::vector<std::string> out;
  for (size_t i = 0; i < (*a)->size(); ++i) {
    const auto& e = (**a)[i];
    const std::string where = pointer_to(key) + "/" + std::to_string(i);
    if (!e.is_string() || e.get<std::string>().empty())
      return bad_input(file_, where, "must be a non-empty string");
    std::string s = e.get<std::string>();
    if (unique && std::find(out.begin(), out.end(), s) != out.end())
      return bad_input(file_, where, "'" + s + "' appears twice");
    out.push_back(std::move(s));
  }
  return out;
}

Result<const KeySpelling*> JsonObject::spelling(const std::string& si_key, std::initializer_list<KeySpelling> synonyms,
                                                KeySpelling& storage) {
  std::vector<KeySpelling> all{KeySpelling{si_key, 1.0}};
  if (auto seed = seed_unit_key(si_key)) all.push_back(*seed);
  all.insert(all.end(), synonyms.begin(), synonyms.end());
  const KeySpelling* used = nullptr;
  for (const KeySpelling& s : all) {
    seen_.insert(s.key);
    if (!has(s.key)) continue;
    if (used) return error_at(s.key, "conflicts with " + used->key + "; give the quantity once");
    storage = s;
    used = &storage;
  }
  if (used && aliases_ && used->key != si_key) (*aliases_)[pointer_to(si_key)] = pointer_to(used->key);
  return used;
}

Status JsonObject::quantity(const std::string& si_key, double& out, std::initializer_list<KeySpelling> synonyms) {
  KeySpelling storage;
  auto used = spelling(si_key, synonyms, storage);
  HERITAGE_TRY(used);
  if (!*used) return {};
  auto x = number((*used)->key, -HUGE_VAL, HUGE_VAL);
  HERITAGE_TRY(x);
  out = *x * (*used)->to_si;
  return {};
}

Status JsonObject::quantity_array(const std::string& si_key, double* out, size_t n) {
  KeySpelling storage;
  auto used = spelling(si_key, {}, storage);
  HERITAGE_TRY(used);
  if (!*used) return {};
  const std::string& key = (*used)->key;
  const nlohmann::json& v = value_.at(key);
  if (!v.is_array() || v.size() != n) return error_at(key, "must be an array of " + std::to_string(n) + " numbers");
  for (size_t i = 0; i < n; ++i) {
    const std::string where = pointer_to(key) + "/" + std::to_string(i);
    if (!v[i].is_number()) return bad_input(file_, where, "must be a number, not " + type_name(v[i]));
    const double x = v[i].get<double>();
    if (!std::isfinite(x)) return bad_input(file_, where, "must be finite");
    out[i] = x * (*used)->to_si;
  }
  return {};
}

bool JsonObject::has_quantity(const std::string& si_key, std::initializer_list<KeySpelling> synonyms) const {
  if (has(si_key)) return true;
  if (auto seed = seed_unit_key(si_key); seed && has(seed->key)) return true;
  for (const KeySpelling& s : synonyms)
    if (has(s.key)) return true;
  return false;
}

std::string JsonObject::used_pointer(const std::string& si_key) const {
  const std::string p = pointer_to(si_key);
  if (aliases_) {
    const auto it = aliases_->find(p);
    if (it != aliases_->end()) return it->second;
  }
  return p;
}

Status JsonObject::no_unknown_keys() const {
  if (!value_.is_object()) return {};
  for (const auto& [k, v] : value_.items()) {
    (void)v;
    if (!seen_.count(k)) return error_at(k, "is not a known field");
  }
  return {};
}

}  // namespace heritage::common
