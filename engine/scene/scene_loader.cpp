// Scene JSON: parsing into the Scene struct, and the canonical writer.
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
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
using common::Status;

// RFC 6901 token escaping, shared with every JSON reader of the project.
std::string escape_pointer_token(std::string_view key) { return common::JsonObject::escape(std::string(key)); }

struct Alt {
  const char* key;
  double scale;  // multiply the file's number by this to get SI
};

struct Ctx {
  std::string file;
  KeyAliases aliases;
  common::Error err(const std::string& ptr, std::string reason) const {
    return common::bad_input(file, ptr, std::move(reason));
  }
};

// Reads one JSON object's fields, remembering which keys were consumed so that
// finish() can name any unknown (misspelt) field.
class Obj {
 public:
  Obj(Ctx& ctx, const json& j, std::string ptr) : ctx_(ctx), j_(j), ptr_(std::move(ptr)) {}

  Status require_object() const {
    if (!j_.is_object()) return ctx_.err(ptr_.empty() ? "/" : ptr_, "must be a JSON object");
    return {};
  }
  std::string at(std::string_view key) const { return ptr_ + "/" + escape_pointer_token(key); }
  bool has(const char* key) const { return j_.contains(key); }
  const json& operator[](const char* key) { seen_.emplace_back(key); return j_.at(key); }

  // A number under its SI key or one alternative unit key (not both).
  Status number(const char* si_key, double& out, std::initializer_list<Alt> alts = {}) {
    const char* used = nullptr;
    double scale = 1.0;
    if (j_.contains(si_key)) used = si_key;
    for (const Alt& a : alts) {
      if (!j_.contains(a.key)) continue;
      if (used) return ctx_.err(at(a.key), std::string("conflicts with ") + used + "; give the quantity once");
      used = a.key;
      scale = a.scale;
    }
    if (!used) return {};
    seen_.emplace_back(used);
    const json& v = j_.at(used);
    if (!v.is_number()) return ctx_.err(at(used), "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) return ctx_.err(at(used), "must be a finite number");
    out = x * scale;
    if (used != si_key) ctx_.aliases[at(si_key)] = at(used);
    return {};
  }

  Status integer(const char* key, int& out) {
    if (!j_.contains(key)) return {};
    seen_.emplace_back(key);
    const json& v = j_.at(key);
    if (!v.is_number_integer()) return ctx_.err(at(key), "must be an integer");
    const auto x = v.get<long long>();
    if (x < -1000000000LL || x > 1000000000LL) return ctx_.err(at(key), "is out of range");
    out = static_cast<int>(x);
    return {};
  }

  Status string(const char* key, std::string& out, bool required = false) {
    if (!j_.contains(key)) {
      if (required) return ctx_.err(at(key), "is required");
      return {};
    }
    seen_.emplace_back(key);
    const json& v = j_.at(key);
    if (!v.is_string()) return ctx_.err(at(key), "must be a string");
    out = v.get<std::string>();
    return {};
  }

  template <int N>
  Status vector(const char* si_key, glm::vec<N, double>& out, std::initializer_list<Alt> alts = {}) {
    const char* used = nullptr;
    double scale = 1.0;
    if (j_.contains(si_key)) used = si_key;
    for (const Alt& a : alts) {
      if (!j_.contains(a.key)) continue;
      if (used) return ctx_.err(at(a.key), std::string("conflicts with ") + used + "; give the quantity once");
      used = a.key;
      scale = a.scale;
    }
    if (!used) return {};
    seen_.emplace_back(used);
    const json& v = j_.at(used);
    if (!v.is_array() || v.size() != static_cast<std::size_t>(N))
      return ctx_.err(at(used), "must be an array of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i) {
      const json& e = v[static_cast<std::size_t>(i)];
      const std::string p = at(used) + "/" + std::to_string(i);
      if (!e.is_number()) return ctx_.err(p, "must be a number");
      const double x = e.get<double>();
      if (!std::isfinite(x)) return ctx_.err(p, "must be a finite number");
      out[i] = x * scale;
    }
    if (used != si_key) ctx_.aliases[at(si_key)] = at(used);
    return {};
  }

  Status finish() const {
    if (!j_.is_object()) return {};
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      bool known = false;
      for (const auto& s : seen_)
        if (s == it.key()) known = true;
      if (!known) return ctx_.err(at(it.key()), "unknown field");
    }
    return {};
  }
  void ignore(const char* key) { seen_.emplace_back(key); }
  const std::string& ptr() const { return ptr_; }

 private:
  Ctx& ctx_;
  const json& j_;
  std::string ptr_;
  std::vector<std::string> seen_;
};

#define MM(key) Alt{key, 1e-3}

Status parse_shading(Ctx& ctx, const json& j, const std::string& ptr, Shading& out) {
  Obj o(ctx, j, ptr);
  HERITAGE_TRY(o.require_object());
  std::string model;
  HERITAGE_TRY(o.string("model", model, true));
  if (model == "cook_torrance") {
    CookTorranceShading s;
    HERITAGE_TRY(o.vector<3>("base_color_linear", s.base_color_linear));
    HERITAGE_TRY(o.number("roughness", s.roughness));
    HERITAGE_TRY(o.number("f0", s.f0));
    HERITAGE_TRY(o.number("metallic", s.metallic));
    out = s;
  } else if (model == "kajiya_kay") {
    KajiyaKayShading s;
    HERITAGE_TRY(o.vector<3>("thread_color_linear", s.thread_color_linear));
    HERITAGE_TRY(o.number("ambient", s.ambient));
    HERITAGE_TRY(o.number("diffuse", s.diffuse));
    HERITAGE_TRY(o.number("specular", s.specular));
    HERITAGE_TRY(o.number("exponent", s.exponent));
    out = s;
  } else if (model == "blinn_phong") {
    BlinnPhongShading s;
    HERITAGE_TRY(o.vector<3>("diffuse_color_linear", s.diffuse_color_linear));
    HERITAGE_TRY(o.number("specular", s.specular));
    HERITAGE_TRY(o.number("shininess", s.shininess));
    out = s;
  } else {
    return ctx.err(o.at("model"), "unknown shading model \"" + model +
                                      "\" (expected cook_torrance, kajiya_kay or blinn_phong)");
  }
  return o.finish();
}

Status parse_materials(Ctx& ctx, const json& j, Scene& scene) {
  if (!j.is_object()) return ctx.err("/materials", "must be an object of named materials");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string ptr = "/materials/" + escape_pointer_token(it.key());
    Obj o(ctx, it.value(), ptr);
    HERITAGE_TRY(o.require_object());
    Material m;
    m.name = it.key();
    std::string kind;
    HERITAGE_TRY(o.string("kind", kind, true));
    if (kind == "rigid") m.kind = MaterialKind::rigid;
    else if (kind == "soft") m.kind = MaterialKind::soft;
    else return ctx.err(o.at("kind"), "must be \"rigid\" or \"soft\"");
    if (!o.has("shading")) return ctx.err(o.at("shading"), "is required");
    HERITAGE_TRY(parse_shading(ctx, o["shading"], o.at("shading"), m.shading));
    std::string description;
    HERITAGE_TRY(o.string("description", description));
    HERITAGE_TRY(o.finish());
    scene.materials.push_back(std::move(m));
  }
  return {};
}

Status parse_contact(Ctx& ctx, const json& j, const std::string& ptr, ContactParams& c) {
  Obj o(ctx, j, ptr);
  HERITAGE_TRY(o.require_object());
  HERITAGE_TRY(o.number("stiffness_N_per_m", c.stiffness_N_per_m, {Alt{"stiffness_N_per_mm", 1e3}}));
  HERITAGE_TRY(o.number("damping_Ns_per_m", c.damping_Ns_per_m, {Alt{"damping_Ns_per_mm", 1e3}}));
  HERITAGE_TRY(o.number("friction_coefficient", c.friction_coefficient));
  HERITAGE_TRY(o.number("friction_velocity_m_per_s", c.friction_velocity_m_per_s, {MM("friction_velocity_mm_per_s")}));
  HERITAGE_TRY(o.number("ramp_time_s", c.ramp_time_s));
  return o.finish();
}

Status parse_vase(Ctx& ctx, const json& j, const std::string& ptr, VaseSpec& v) {
  Obj o(ctx, j, ptr);
  HERITAGE_TRY(o.require_object());
  HERITAGE_TRY(o.string("material", v.material, true));
  HERITAGE_TRY(o.vector<3>("base_center_m", v.base_center_m, {MM("base_center_mm")}));
  const char* profile_key = o.has("profile_m") ? "profile_m" : o.has("profile_mm") ? "profile_mm" : nullptr;
  if (!profile_key) return ctx.err(o.at("profile_m"), "is required (an array of [radius, height] pairs)");
  if (o.has("profile_m") && o.has("profile_mm")) return ctx.err(o.at("profile_mm"), "conflicts with profile_m");
  const double scale = profile_key == std::string("profile_mm") ? 1e-3 : 1.0;
  const json& p = o[profile_key];
  const std::string pptr = o.at(profile_key);
  if (!p.is_array()) return ctx.err(pptr, "must be an array of [radius, height] pairs");
  v.profile.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string eptr = pptr + "/" + std::to_string(i);
    if (!p[i].is_array() || p[i].size() != 2 || !p[i][0].is_number() || !p[i][1].is_number())
      return ctx.err(eptr, "must be a [radius, height] pair of numbers");
    const double r = p[i][0].get<double>(), h = p[i][1].get<double>();
    if (!std::isfinite(r) || !std::isfinite(h)) return ctx.err(eptr, "must be finite numbers");
    v.profile.push_back(ProfilePoint{r * scale, h * scale});
  }
  if (profile_key != std::string("profile_m")) ctx.aliases[o.at("profile_m")] = pptr;
  std::string interp;
  HERITAGE_TRY(o.string("interpolation", interp));
  if (!interp.empty()) {
    if (interp == "linear") v.interpolation = ProfileInterpolation::linear;
    else if (interp == "smooth") v.interpolation = ProfileInterpolation::smooth;
    else return ctx.err(o.at("interpolation"), "must be \"linear\" or \"smooth\"");
  }
  HERITAGE_TRY(o.integer("profile_samples", v.profile_samples));
  HERITAGE_TRY(o.number("angular_velocity_rad_per_s", v.angular_velocity_rad_per_s));
  if (o.has("contact")) HERITAGE_TRY(parse_contact(ctx, o["contact"], o.at("contact"), v.contact));
  return o.finish();
}

Status parse_hoop(Ctx& ctx, const json& j, const std::string& ptr, HoopSpec& h) {
  Obj o(ctx, j, ptr);
  HERITAGE_TRY(o.require_object());
  HERITAGE_TRY(o.string("fabric_material", h.fabric_material, true));
  HERITAGE_TRY(o.string("ring_material", h.ring_material));
  HERITAGE_TRY(o.vector<3>("center_m", h.center_m, {MM("center_mm")}));
  HERITAGE_TRY(o.number("radius_m", h.radius_m, {MM("radius_mm")}));
  HERITAGE_TRY(o.number("thread_direction_rad", h.thread_direction_rad));
  if (o.has("fabric")) {
    Obj f(ctx, o["fabric"], o.at("fabric"));
    HERITAGE_TRY(f.require_object());
    HERITAGE_TRY(f.integer("grid_nodes", h.fabric.grid_nodes));
    HERITAGE_TRY(f.number("tension_N_per_m", h.fabric.tension_N_per_m, {Alt{"tension_N_per_mm", 1e3}}));
    HERITAGE_TRY(f.number("damping_Ns_per_m3", h.fabric.damping_Ns_per_m3));
    HERITAGE_TRY(f.integer("solver_sweeps", h.fabric.solver_sweeps));
    HERITAGE_TRY(f.finish());
  }
  if (o.has("puncture")) {
    PunctureParams& p = h.puncture;
    Obj u(ctx, o["puncture"], o.at("puncture"));
    HERITAGE_TRY(u.require_object());
    HERITAGE_TRY(u.number("beta", p.beta));
    // alpha's unit depends on beta: N/mm^beta = 1000^beta N/m^beta.
    if (u.has("alpha_N_per_m_pow_beta") && u.has("alpha_N_per_mm_pow_beta"))
      return ctx.err(u.at("alpha_N_per_mm_pow_beta"), "conflicts with alpha_N_per_m_pow_beta; give the quantity once");
    HERITAGE_TRY(u.number("alpha_N_per_m_pow_beta", p.alpha_N_per_m_pow_beta,
                          {Alt{"alpha_N_per_mm_pow_beta", std::pow(1e3, p.beta)}}));
    HERITAGE_TRY(u.number("yield_force_N", p.yield_force_N));
    HERITAGE_TRY(u.number("drop_force_N", p.drop_force_N));
    HERITAGE_TRY(u.number("drop_time_s", p.drop_time_s));
    HERITAGE_TRY(u.number("friction_coefficient", p.friction_coefficient));
    HERITAGE_TRY(u.number("grip_normal_force_N", p.grip_normal_force_N));
    HERITAGE_TRY(u.number("grip_stiffness_N_per_m", p.grip_stiffness_N_per_m, {Alt{"grip_stiffness_N_per_mm", 1e3}}));
    HERITAGE_TRY(u.number("lateral_stiffness_N_per_m", p.lateral_stiffness_N_per_m,
                          {Alt{"lateral_stiffness_N_per_mm", 1e3}}));
    HERITAGE_TRY(u.number("lateral_damping_Ns_per_m", p.lateral_damping_Ns_per_m));
    HERITAGE_TRY(u.number("lateral_max_force_N", p.lateral_max_force_N));
    HERITAGE_TRY(u.number("hole_radius_m", p.hole_radius_m, {MM("hole_radius_mm")}));
    HERITAGE_TRY(u.number("exit_hysteresis_m", p.exit_hysteresis_m, {MM("exit_hysteresis_mm")}));
    HERITAGE_TRY(u.integer("max_holes", p.max_holes));
    HERITAGE_TRY(u.finish());
  }
  return o.finish();
}

Status parse_tool(Ctx& ctx, const json& j, const std::string& ptr, ToolSpec& t) {
  Obj o(ctx, j, ptr);
  HERITAGE_TRY(o.require_object());
  std::string kind;
  HERITAGE_TRY(o.string("kind", kind));
  if (!kind.empty()) {
    if (kind == "brush") t.kind = ToolKind::brush;
    else if (kind == "needle") t.kind = ToolKind::needle;
    else return ctx.err(o.at("kind"), "must be \"brush\" or \"needle\"");
  }
  HERITAGE_TRY(o.number("tip_radius_m", t.tip_radius_m, {MM("tip_radius_mm")}));
  HERITAGE_TRY(o.number("length_m", t.length_m, {MM("length_mm")}));
  HERITAGE_TRY(o.number("max_force_N", t.max_force_N));
  return o.finish();
}

Status parse_glazing(Ctx& ctx, const json& j, const std::string& ptr, GlazingTaskSpec& g) {
  Obj o(ctx, j, ptr);
  HERITAGE_TRY(o.require_object());
  HERITAGE_TRY(o.string("glaze_material", g.glaze_material, true));
  HERITAGE_TRY(o.integer("map_width", g.map_width));
  HERITAGE_TRY(o.integer("map_height", g.map_height));
  HERITAGE_TRY(o.number("target_band_begin", g.target_band_begin));
  HERITAGE_TRY(o.number("target_band_end", g.target_band_end));
  HERITAGE_TRY(o.number("target_distance_m", g.target_distance_m, {MM("target_distance_mm")}));
  HERITAGE_TRY(o.number("distance_sigma_m", g.distance_sigma_m, {MM("distance_sigma_mm")}));
  HERITAGE_TRY(o.number("deposition_rate_m_per_s", g.deposition_rate_m_per_s, {MM("deposition_rate_mm_per_s")}));
  HERITAGE_TRY(o.number("target_thickness_m", g.target_thickness_m, {MM("target_thickness_mm")}));
  HERITAGE_TRY(o.number("coverage_threshold_fraction", g.coverage_threshold_fraction));
  HERITAGE_TRY(o.number("completion_coverage_fraction", g.completion_coverage_fraction));
  HERITAGE_TRY(o.number("uniformity_tolerance_fraction", g.uniformity_tolerance_fraction));
  HERITAGE_TRY(o.number("time_limit_s", g.time_limit_s));
  return o.finish();
}

Status parse_embroidery(Ctx& ctx, const json& j, const std::string& ptr, EmbroideryTaskSpec& e) {
  Obj o(ctx, j, ptr);
  HERITAGE_TRY(o.require_object());
  HERITAGE_TRY(o.integer("stitch_count", e.stitch_count));
  HERITAGE_TRY(o.number("spacing_m", e.spacing_m, {MM("spacing_mm")}));
  HERITAGE_TRY(o.number("line_separation_m", e.line_separation_m, {MM("line_separation_mm")}));
  HERITAGE_TRY(o.vector<2>("center_offset_m", e.center_offset_m, {MM("center_offset_mm")}));
  HERITAGE_TRY(o.number("direction_rad", e.direction_rad));
  HERITAGE_TRY(o.number("tolerance_m", e.tolerance_m, {MM("tolerance_mm")}));
  HERITAGE_TRY(o.number("time_limit_s", e.time_limit_s));
  return o.finish();
}

Status parse_document(Ctx& ctx, const json& doc, Scene& scene) {
  Obj top(ctx, doc, "");
  HERITAGE_TRY(top.require_object());
  top.ignore("$schema");
  HERITAGE_TRY(top.string("name", scene.name, true));
  std::string description;
  HERITAGE_TRY(top.string("description", description));
  if (!top.has("effects")) return ctx.err("/effects", "is required (the effects the scene needs)");
  const json& effects = top["effects"];
  if (!effects.is_array()) return ctx.err("/effects", "must be an array of effect names");
  for (std::size_t i = 0; i < effects.size(); ++i) {
    const std::string p = "/effects/" + std::to_string(i);
    if (!effects[i].is_string()) return ctx.err(p, "must be a string");
    const auto name = effects[i].get<std::string>();
    const auto e = parse_effect(name);
    if (!e) {
      std::string known;
      for (Effect k : all_effects) known += (known.empty() ? "" : ", ") + std::string(effect_name(k));
      return ctx.err(p, "unknown effect \"" + name + "\" (known: " + known + ")");
    }
    if (scene.effects.has(*e)) return ctx.err(p, "effect \"" + name + "\" is named twice");
    scene.effects = scene.effects.with(*e);
  }
  if (!top.has("materials")) return ctx.err("/materials", "is required");
  HERITAGE_TRY(parse_materials(ctx, top["materials"], scene));
  if (!top.has("objects")) return ctx.err("/objects", "is required");
  {
    Obj objects(ctx, top["objects"], "/objects");
    HERITAGE_TRY(objects.require_object());
    if (objects.has("vase")) {
      scene.vase.emplace();
      HERITAGE_TRY(parse_vase(ctx, objects["vase"], "/objects/vase", *scene.vase));
    }
    if (objects.has("hoop")) {
      scene.hoop.emplace();
      HERITAGE_TRY(parse_hoop(ctx, objects["hoop"], "/objects/hoop", *scene.hoop));
    }
    if (objects.has("tool")) HERITAGE_TRY(parse_tool(ctx, objects["tool"], "/objects/tool", scene.tool));
    HERITAGE_TRY(objects.finish());
  }
  if (top.has("tasks")) {
    Obj tasks(ctx, top["tasks"], "/tasks");
    HERITAGE_TRY(tasks.require_object());
    if (tasks.has("glazing")) {
      scene.glazing.emplace();
      HERITAGE_TRY(parse_glazing(ctx, tasks["glazing"], "/tasks/glazing", *scene.glazing));
    }
    if (tasks.has("embroidery")) {
      scene.embroidery.emplace();
      HERITAGE_TRY(parse_embroidery(ctx, tasks["embroidery"], "/tasks/embroidery", *scene.embroidery));
    }
    HERITAGE_TRY(tasks.finish());
  }
  HERITAGE_TRY(top.integer("event_capacity", scene.event_capacity));
  return top.finish();
}

json color(const glm::dvec3& c) { return json::array({c.x, c.y, c.z}); }

}  // namespace

common::Result<Scene> parse_scene(const nlohmann::json& document, const std::string& file) {
  Ctx ctx{file, {}};
  Scene scene;
  scene.source_file = file;
  HERITAGE_TRY(parse_document(ctx, document, scene));
  HERITAGE_TRY(validate_scene(scene, &ctx.aliases));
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
      sh = {{"model", "cook_torrance"}, {"base_color_linear", color(c->base_color_linear)},
            {"roughness", c->roughness}, {"f0", c->f0}, {"metallic", c->metallic}};
    } else if (const auto* k = std::get_if<KajiyaKayShading>(&m.shading)) {
      sh = {{"model", "kajiya_kay"}, {"thread_color_linear", color(k->thread_color_linear)},
            {"ambient", k->ambient}, {"diffuse", k->diffuse}, {"specular", k->specular},
            {"exponent", k->exponent}};
    } else if (const auto* b = std::get_if<BlinnPhongShading>(&m.shading)) {
      sh = {{"model", "blinn_phong"}, {"diffuse_color_linear", color(b->diffuse_color_linear)},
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
