// Scene JSON: parsing into the Scene struct (common::JsonObject, as every
// input file of the project), and the canonical writer.
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/scene/scene.hpp"
#include "engine/scene/scene_validation.hpp"

#include "common/json_reader.hpp"

namespace heritage::engine {

namespace {

using json = nlohmann::json;
using common::JsonObject;
using common::Status;

constexpr long long kIntMax = 1000000000LL;  // integers are range-checked by validate_scene

Status read_int(JsonObject& o, const char* key, int& out) {
  auto x = o.integer(key, -kIntMax, kIntMax, out);
  HERITAGE_TRY(x);
  out = static_cast<int>(*x);
  return {};
}

Status read_string(JsonObject& o, const char* key, std::string& out, bool required = false) {
  auto x = required ? o.string(key) : o.string(key, out);
  HERITAGE_TRY(x);
  out = *x;
  return {};
}

Status read_vec3(JsonObject& o, const char* si_key, glm::dvec3& out) { return o.quantity_array(si_key, &out.x, 3); }

// Plain quantities under their SI keys (or seed-unit spellings), in order.
struct Field {
  const char* si_key;
  double* value;
};
Status read_fields(JsonObject& o, std::initializer_list<Field> fields) {
  for (const Field& f : fields) HERITAGE_TRY(o.quantity(f.si_key, *f.value));
  return {};
}

// Reads the object under `key` with read(JsonObject&), if the key is present.
template <typename Read>
Status optional_object(JsonObject& o, const char* key, Read&& read) {
  if (!o.has(key)) return {};
  auto child = o.object(key);
  HERITAGE_TRY(child);
  return read(*child);
}

Status parse_shading(JsonObject& o, Shading& out) {
  std::vector<std::string> models;
  for (ShadingModel m : all_shading_models) models.emplace_back(to_string(m));
  auto name = o.enumeration("model", models);
  HERITAGE_TRY(name);
  switch (*shading_model_named(*name)) {
    case ShadingModel::cook_torrance: {
      CookTorranceShading s;
      HERITAGE_TRY(read_vec3(o, "base_color_linear", s.base_color_linear));
      HERITAGE_TRY(read_fields(o, {{"roughness", &s.roughness}, {"f0", &s.f0}, {"metallic", &s.metallic}}));
      out = s;
      break;
    }
    case ShadingModel::kajiya_kay: {
      KajiyaKayShading s;
      HERITAGE_TRY(read_vec3(o, "thread_color_linear", s.thread_color_linear));
      HERITAGE_TRY(read_fields(o, {{"ambient", &s.ambient}, {"diffuse", &s.diffuse}, {"specular", &s.specular},
                                   {"exponent", &s.exponent}}));
      out = s;
      break;
    }
    case ShadingModel::blinn_phong: {
      BlinnPhongShading s;
      HERITAGE_TRY(read_vec3(o, "diffuse_color_linear", s.diffuse_color_linear));
      HERITAGE_TRY(read_fields(o, {{"specular", &s.specular}, {"shininess", &s.shininess}}));
      out = s;
      break;
    }
  }
  return o.no_unknown_keys();
}

Status parse_materials(JsonObject& materials, common::KeyAliases* aliases, Scene& scene) {
  for (const auto& [name, value] : materials.value().items()) {
    JsonObject o(value, materials.file(), materials.pointer_to(name), aliases);
    HERITAGE_TRY(o.expect_object());
    Material m;
    m.name = name;
    auto kind = o.enumeration("kind", {"rigid", "soft"});
    HERITAGE_TRY(kind);
    m.kind = *kind == "rigid" ? MaterialKind::rigid : MaterialKind::soft;
    auto shading = o.object("shading");
    HERITAGE_TRY(shading);
    HERITAGE_TRY(parse_shading(*shading, m.shading));
    HERITAGE_TRY(o.string("description", std::string()));
    HERITAGE_TRY(o.no_unknown_keys());
    scene.materials.push_back(std::move(m));
  }
  return {};
}

// The meridian profile: [radius, height] pairs under profile_m or profile_mm.
Status parse_profile(JsonObject& o, common::KeyAliases* aliases, VaseSpec& v) {
  const auto seed = common::seed_unit_key("profile_m");
  if (o.has("profile_m") && o.has(seed->key)) return o.error_at(seed->key, "conflicts with profile_m");
  const bool si = !o.has(seed->key);
  const std::string key = si ? "profile_m" : seed->key;
  const double scale = si ? 1.0 : seed->to_si;
  if (!o.has(key)) return o.error_at("profile_m", "is required (an array of [radius, height] pairs)");
  o.ignore("profile_m");
  auto points = o.array(key);
  HERITAGE_TRY(points);
  v.profile.clear();
  for (std::size_t i = 0; i < (*points)->size(); ++i) {
    const json& q = (**points)[i];
    const std::string where = o.pointer_to(key) + "/" + std::to_string(i);
    if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number())
      return common::bad_input(o.file(), where, "must be a [radius, height] pair of numbers");
    const double r = q[0].get<double>(), h = q[1].get<double>();
    if (!std::isfinite(r) || !std::isfinite(h)) return common::bad_input(o.file(), where, "must be finite numbers");
    v.profile.push_back(ProfilePoint{r * scale, h * scale});
  }
  if (!si && aliases) (*aliases)[o.pointer_to("profile_m")] = o.pointer_to(key);
  return {};
}

Status parse_vase(JsonObject& o, common::KeyAliases* aliases, VaseSpec& v) {
  HERITAGE_TRY(read_string(o, "material", v.material, true));
  HERITAGE_TRY(read_vec3(o, "base_center_m", v.base_center_m));
  HERITAGE_TRY(parse_profile(o, aliases, v));
  auto interpolation = o.enumeration("interpolation", {"linear", "smooth"},
                                     std::string(v.interpolation == ProfileInterpolation::linear ? "linear" : "smooth"));
  HERITAGE_TRY(interpolation);
  v.interpolation = *interpolation == "linear" ? ProfileInterpolation::linear : ProfileInterpolation::smooth;
  HERITAGE_TRY(read_int(o, "profile_samples", v.profile_samples));
  HERITAGE_TRY(o.quantity("angular_velocity_rad_per_s", v.angular_velocity_rad_per_s));
  HERITAGE_TRY(optional_object(o, "contact", [&](JsonObject& c) { return read_contact(c, v.contact); }));
  return o.no_unknown_keys();
}

Status parse_hoop(JsonObject& o, HoopSpec& h) {
  HERITAGE_TRY(read_string(o, "fabric_material", h.fabric_material, true));
  HERITAGE_TRY(read_string(o, "ring_material", h.ring_material));
  HERITAGE_TRY(read_vec3(o, "center_m", h.center_m));
  HERITAGE_TRY(read_fields(o, {{"radius_m", &h.radius_m}, {"thread_direction_rad", &h.thread_direction_rad}}));
  HERITAGE_TRY(optional_object(o, "fabric", [&](JsonObject& f) -> Status {
    HERITAGE_TRY(read_int(f, "grid_nodes", h.fabric.grid_nodes));
    HERITAGE_TRY(read_fields(f, {{"tension_N_per_m", &h.fabric.tension_N_per_m},
                                 {"damping_Ns_per_m3", &h.fabric.damping_Ns_per_m3}}));
    HERITAGE_TRY(read_int(f, "solver_sweeps", h.fabric.solver_sweeps));
    return f.no_unknown_keys();
  }));
  HERITAGE_TRY(optional_object(o, "puncture", [&](JsonObject& u) { return read_puncture(u, h.puncture); }));
  return o.no_unknown_keys();
}

Status parse_tool(JsonObject& o, ToolSpec& t) {
  auto kind = o.enumeration("kind", {"brush", "needle"}, std::string(t.kind == ToolKind::brush ? "brush" : "needle"));
  HERITAGE_TRY(kind);
  t.kind = *kind == "brush" ? ToolKind::brush : ToolKind::needle;
  HERITAGE_TRY(read_fields(
      o, {{"tip_radius_m", &t.tip_radius_m}, {"length_m", &t.length_m}, {"max_force_N", &t.max_force_N}}));
  return o.no_unknown_keys();
}

Status parse_glazing(JsonObject& o, GlazingTaskSpec& g) {
  HERITAGE_TRY(read_string(o, "glaze_material", g.glaze_material, true));
  HERITAGE_TRY(read_int(o, "map_width", g.map_width));
  HERITAGE_TRY(read_int(o, "map_height", g.map_height));
  HERITAGE_TRY(read_fields(o, {{"target_band_begin", &g.target_band_begin},
                               {"target_band_end", &g.target_band_end},
                               {"target_distance_m", &g.target_distance_m},
                               {"distance_sigma_m", &g.distance_sigma_m},
                               {"deposition_rate_m_per_s", &g.deposition_rate_m_per_s},
                               {"deposition_period_s", &g.deposition_period_s},
                               {"target_thickness_m", &g.target_thickness_m},
                               {"coverage_threshold_fraction", &g.coverage_threshold_fraction},
                               {"completion_coverage_fraction", &g.completion_coverage_fraction},
                               {"uniformity_tolerance_fraction", &g.uniformity_tolerance_fraction},
                               {"time_limit_s", &g.time_limit_s}}));
  return o.no_unknown_keys();
}

Status parse_embroidery(JsonObject& o, EmbroideryTaskSpec& e) {
  HERITAGE_TRY(read_int(o, "stitch_count", e.stitch_count));
  HERITAGE_TRY(read_fields(o, {{"spacing_m", &e.spacing_m}, {"line_separation_m", &e.line_separation_m}}));
  HERITAGE_TRY(o.quantity_array("center_offset_m", &e.center_offset_m.x, 2));
  HERITAGE_TRY(read_fields(
      o, {{"direction_rad", &e.direction_rad}, {"tolerance_m", &e.tolerance_m}, {"time_limit_s", &e.time_limit_s}}));
  return o.no_unknown_keys();
}

Status parse_effects(JsonObject& top, Scene& scene) {
  if (!top.has("effects")) return top.error_at("effects", "is required (the effects the scene needs)");
  auto effects = top.array("effects");
  HERITAGE_TRY(effects);
  for (std::size_t i = 0; i < (*effects)->size(); ++i) {
    const json& e = (**effects)[i];
    const std::string where = top.pointer_to("effects") + "/" + std::to_string(i);
    if (!e.is_string()) return common::bad_input(top.file(), where, "must be a string");
    const auto name = e.get<std::string>();
    const auto effect = parse_effect(name);
    if (!effect) {
      std::string known;
      for (Effect k : all_effects) known += (known.empty() ? "" : ", ") + std::string(effect_name(k));
      return common::bad_input(top.file(), where, "unknown effect \"" + name + "\" (known: " + known + ")");
    }
    if (scene.effects.has(*effect))
      return common::bad_input(top.file(), where, "effect \"" + name + "\" is named twice");
    scene.effects = scene.effects.with(*effect);
  }
  return {};
}

Status parse_document(JsonObject& top, common::KeyAliases* aliases, Scene& scene) {
  HERITAGE_TRY(top.expect_object());
  top.ignore("$schema");
  HERITAGE_TRY(read_string(top, "name", scene.name, true));
  HERITAGE_TRY(top.string("description", std::string()));
  HERITAGE_TRY(parse_effects(top, scene));
  auto materials = top.object("materials");
  HERITAGE_TRY(materials);
  HERITAGE_TRY(parse_materials(*materials, aliases, scene));
  auto objects = top.object("objects");
  HERITAGE_TRY(objects);
  HERITAGE_TRY(optional_object(*objects, "vase", [&](JsonObject& o) { return parse_vase(o, aliases, scene.vase.emplace()); }));
  HERITAGE_TRY(optional_object(*objects, "hoop", [&](JsonObject& o) { return parse_hoop(o, scene.hoop.emplace()); }));
  HERITAGE_TRY(optional_object(*objects, "tool", [&](JsonObject& o) { return parse_tool(o, scene.tool); }));
  HERITAGE_TRY(objects->no_unknown_keys());
  HERITAGE_TRY(optional_object(top, "tasks", [&](JsonObject& tasks) -> Status {
    HERITAGE_TRY(optional_object(tasks, "glazing", [&](JsonObject& o) { return parse_glazing(o, scene.glazing.emplace()); }));
    HERITAGE_TRY(optional_object(tasks, "embroidery",
                                 [&](JsonObject& o) { return parse_embroidery(o, scene.embroidery.emplace()); }));
    return tasks.no_unknown_keys();
  }));
  HERITAGE_TRY(read_int(top, "event_capacity", scene.event_capacity));
  return top.no_unknown_keys();
}

json color(const glm::dvec3& c) { return json::array({c.x, c.y, c.z}); }

}  // namespace


Status read_contact(JsonObject& o, ContactParams& c) {
  HERITAGE_TRY(read_fields(o, {{"stiffness_N_per_m", &c.stiffness_N_per_m},
                               {"damping_Ns_per_m", &c.damping_Ns_per_m},
                               {"friction_coefficient", &c.friction_coefficient},
                               {"friction_velocity_m_per_s", &c.friction_velocity_m_per_s},
                               {"ramp_time_s", &c.ramp_time_s}}));
  return o.no_unknown_keys();
}

Status read_puncture(JsonObject& o, PunctureParams& p) {
  HERITAGE_TRY(o.quantity("beta", p.beta));
  // alpha's unit depends on beta: N/mm^beta = 1000^beta N/m^beta.
  HERITAGE_TRY(o.quantity("alpha_N_per_m_pow_beta", p.alpha_N_per_m_pow_beta,
                          {{"alpha_N_per_mm_pow_beta", std::pow(1e3, p.beta)}}));
  HERITAGE_TRY(o.quantity("yield_force_N", p.yield_force_N));
  HERITAGE_TRY(o.quantity("drop_force_N", p.drop_force_N, {{"pop_drop_N", 1.0}}));
  HERITAGE_TRY(o.quantity("drop_time_s", p.drop_time_s, {{"pop_duration_s", 1.0}}));
  HERITAGE_TRY(o.quantity("friction_coefficient", p.friction_coefficient));
  HERITAGE_TRY(o.quantity("grip_normal_force_N", p.grip_normal_force_N, {{"shaft_normal_force_N", 1.0}}));
  HERITAGE_TRY(read_fields(o, {{"grip_stiffness_N_per_m", &p.grip_stiffness_N_per_m},
                               {"lateral_stiffness_N_per_m", &p.lateral_stiffness_N_per_m},
                               {"lateral_damping_Ns_per_m", &p.lateral_damping_Ns_per_m},
                               {"lateral_max_force_N", &p.lateral_max_force_N},
                               {"hole_radius_m", &p.hole_radius_m},
                               {"exit_hysteresis_m", &p.exit_hysteresis_m}}));
  HERITAGE_TRY(read_int(o, "max_holes", p.max_holes));
  return o.no_unknown_keys();
}

common::Result<Scene> parse_scene(const nlohmann::json& document, const std::string& file) {
  common::KeyAliases aliases;
  Scene scene;
  scene.source_file = file;
  JsonObject top(document, file, "", &aliases);
  HERITAGE_TRY(parse_document(top, &aliases, scene));
  HERITAGE_TRY(validate_scene(scene, &aliases));
  return scene;
}

common::Result<Scene> parse_scene_text(std::string_view text, const std::string& file) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    // Line and column of the byte nlohmann reports.
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    return common::bad_input(file, "", "invalid JSON at line " + std::to_string(line) + ", column " +
                                           std::to_string(column) + " (" + what +
                                           "); NaN and Infinity are not JSON numbers");
  } catch (const json::out_of_range& e) {  // 406: a number beyond a double's range (found by fuzz_protocol)
    const std::string what = e.what();
    return common::bad_input(file, "", "invalid JSON: " + what.substr(what.find("] ") + 2));
  }
  return parse_scene(doc, file);
}

common::Result<Scene> load_scene(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return common::bad_input(path.string(), "", "cannot open the scene file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_scene_text(ss.str(), path.string());
}

nlohmann::json scene_to_json(const Scene& s) {
  json doc;
  doc["name"] = s.name;
  json effects = json::array();
  for (Effect e : all_effects)
    if (s.effects.has(e)) effects.push_back(std::string(effect_name(e)));
  doc["effects"] = effects;
  json materials = json::object();
  for (const Material& m : s.materials) {
    json jm;
    jm["kind"] = m.kind == MaterialKind::rigid ? "rigid" : "soft";
    json sh;
    if (const auto* c = std::get_if<CookTorranceShading>(&m.shading)) {
      sh = {{"model", to_string(ShadingModel::cook_torrance)}, {"base_color_linear", color(c->base_color_linear)},
            {"roughness", c->roughness}, {"f0", c->f0}, {"metallic", c->metallic}};
    } else if (const auto* k = std::get_if<KajiyaKayShading>(&m.shading)) {
      sh = {{"model", to_string(ShadingModel::kajiya_kay)}, {"thread_color_linear", color(k->thread_color_linear)},
            {"ambient", k->ambient}, {"diffuse", k->diffuse}, {"specular", k->specular},
            {"exponent", k->exponent}};
    } else if (const auto* b = std::get_if<BlinnPhongShading>(&m.shading)) {
      sh = {{"model", to_string(ShadingModel::blinn_phong)}, {"diffuse_color_linear", color(b->diffuse_color_linear)},
            {"specular", b->specular}, {"shininess", b->shininess}};
    }
    jm["shading"] = sh;
    materials[m.name] = jm;
  }
  doc["materials"] = materials;
  json objects = json::object();
  if (s.vase) {
    const VaseSpec& v = *s.vase;
    json profile = json::array();
    for (const auto& p : v.profile) profile.push_back(json::array({p.radius_m, p.height_m}));
    const ContactParams& c = v.contact;
    objects["vase"] = {
        {"material", v.material},
        {"base_center_m", color(v.base_center_m)},
        {"profile_m", profile},
        {"interpolation", v.interpolation == ProfileInterpolation::linear ? "linear" : "smooth"},
        {"profile_samples", v.profile_samples},
        {"angular_velocity_rad_per_s", v.angular_velocity_rad_per_s},
        {"contact",
         {{"stiffness_N_per_m", c.stiffness_N_per_m},
          {"damping_Ns_per_m", c.damping_Ns_per_m},
          {"friction_coefficient", c.friction_coefficient},
          {"friction_velocity_m_per_s", c.friction_velocity_m_per_s},
          {"ramp_time_s", c.ramp_time_s}}}};
  }
  if (s.hoop) {
    const HoopSpec& h = *s.hoop;
    const PunctureParams& p = h.puncture;
    json hoop = {{"fabric_material", h.fabric_material},
                 {"center_m", color(h.center_m)},
                 {"radius_m", h.radius_m},
                 {"thread_direction_rad", h.thread_direction_rad},
                 {"fabric",
                  {{"grid_nodes", h.fabric.grid_nodes},
                   {"tension_N_per_m", h.fabric.tension_N_per_m},
                   {"damping_Ns_per_m3", h.fabric.damping_Ns_per_m3},
                   {"solver_sweeps", h.fabric.solver_sweeps}}},
                 {"puncture",
                  {{"alpha_N_per_m_pow_beta", p.alpha_N_per_m_pow_beta},
                   {"beta", p.beta},
                   {"yield_force_N", p.yield_force_N},
                   {"drop_force_N", p.drop_force_N},
                   {"drop_time_s", p.drop_time_s},
                   {"friction_coefficient", p.friction_coefficient},
                   {"grip_normal_force_N", p.grip_normal_force_N},
                   {"grip_stiffness_N_per_m", p.grip_stiffness_N_per_m},
                   {"lateral_stiffness_N_per_m", p.lateral_stiffness_N_per_m},
                   {"lateral_damping_Ns_per_m", p.lateral_damping_Ns_per_m},
                   {"lateral_max_force_N", p.lateral_max_force_N},
                   {"hole_radius_m", p.hole_radius_m},
                   {"exit_hysteresis_m", p.exit_hysteresis_m},
                   {"max_holes", p.max_holes}}}};
    if (!h.ring_material.empty()) hoop["ring_material"] = h.ring_material;
    objects["hoop"] = hoop;
  }
  objects["tool"] = {{"kind", s.tool.kind == ToolKind::brush ? "brush" : "needle"},
                     {"tip_radius_m", s.tool.tip_radius_m},
                     {"length_m", s.tool.length_m},
                     {"max_force_N", s.tool.max_force_N}};
  doc["objects"] = objects;
  json tasks = json::object();
  if (s.glazing) {
    const GlazingTaskSpec& g = *s.glazing;
    tasks["glazing"] = {{"glaze_material", g.glaze_material},
                        {"map_width", g.map_width},
                        {"map_height", g.map_height},
                        {"target_band_begin", g.target_band_begin},
                        {"target_band_end", g.target_band_end},
                        {"target_distance_m", g.target_distance_m},
                        {"distance_sigma_m", g.distance_sigma_m},
                        {"deposition_rate_m_per_s", g.deposition_rate_m_per_s},
                        {"deposition_period_s", g.deposition_period_s},
                        {"target_thickness_m", g.target_thickness_m},
                        {"coverage_threshold_fraction", g.coverage_threshold_fraction},
                        {"completion_coverage_fraction", g.completion_coverage_fraction},
                        {"uniformity_tolerance_fraction", g.uniformity_tolerance_fraction},
                        {"time_limit_s", g.time_limit_s}};
  }
  if (s.embroidery) {
    const EmbroideryTaskSpec& e = *s.embroidery;
    tasks["embroidery"] = {{"stitch_count", e.stitch_count},
                           {"spacing_m", e.spacing_m},
                           {"line_separation_m", e.line_separation_m},
                           {"center_offset_m", json::array({e.center_offset_m.x, e.center_offset_m.y})},
                           {"direction_rad", e.direction_rad},
                           {"tolerance_m", e.tolerance_m},
                           {"time_limit_s", e.time_limit_s}};
  }
  if (!tasks.empty()) doc["tasks"] = tasks;
  doc["event_capacity"] = s.event_capacity;
  return doc;
}

}  // namespace heritage::engine
