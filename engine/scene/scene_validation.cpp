// Scene validation: every number, and every cross-reference between effects,
// objects, materials and tasks.
#include <cmath>
#include <type_traits>
#include <variant>
#include <set>
#include <string>

#include "engine/scene/scene.hpp"
#include "engine/scene/scene_validation.hpp"

#include "common/json_reader.hpp"

namespace heritage::engine {

ShadingModel shading_model(const Shading& shading) {
  if (std::holds_alternative<CookTorranceShading>(shading)) return ShadingModel::cook_torrance;
  if (std::holds_alternative<KajiyaKayShading>(shading)) return ShadingModel::kajiya_kay;
  return ShadingModel::blinn_phong;
}

Effect shading_effect(const Shading& shading) { return shading_effect(shading_model(shading)); }

Shading reshade(const Shading& current, ShadingModel model) {
  const glm::dvec3 color = std::visit(
      [](const auto& s) -> glm::dvec3 {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, CookTorranceShading>) return s.base_color_linear;
        else if constexpr (std::is_same_v<T, KajiyaKayShading>) return s.thread_color_linear;
        else return s.diffuse_color_linear;
      },
      current);
  switch (model) {
    case ShadingModel::cook_torrance: {
      CookTorranceShading s;
      s.base_color_linear = color;
      return s;
    }
    case ShadingModel::kajiya_kay: {
      KajiyaKayShading s;
      s.thread_color_linear = color;
      return s;
    }
    case ShadingModel::blinn_phong: break;
  }
  BlinnPhongShading s;
  s.diffuse_color_linear = color;
  return s;
}

const Material* Scene::find_material(std::string_view material_name) const {
  for (const Material& m : materials)
    if (m.name == material_name) return &m;
  return nullptr;
}

std::optional<TaskKind> Scene::task_kind() const {
  if (glazing.has_value() == embroidery.has_value()) return std::nullopt;
  return glazing ? TaskKind::glazing : TaskKind::embroidery;
}

const Material* Scene::task_material(TaskKind kind) const {
  if (kind == TaskKind::embroidery) return hoop ? find_material(hoop->fabric_material) : nullptr;
  return vase ? find_material(vase->material) : nullptr;
}

void sync_shading_effects(Scene& scene) {
  EffectSet e = scene.effects.simulated();
  for (const Material& m : scene.materials) e = e.with(shading_effect(m.shading));
  scene.effects = e;
}

namespace {

using common::Status;

std::string escape(std::string_view key) { return common::JsonObject::escape(std::string(key)); }

class Checker {
 public:
  Checker(std::string file, const KeyAliases* aliases) : file_(std::move(file)), aliases_(aliases) {}

  common::Error err(const std::string& ptr, const std::string& reason) const {
    std::string p = ptr;
    if (aliases_) {
      const auto it = aliases_->find(ptr);
      if (it != aliases_->end()) p = it->second;
    }
    return common::bad_input(file_, p, reason);
  }

  static std::string num(double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
  }
  // Ranges: each returns an error naming the field when violated (NaN fails all).
  Status positive(const std::string& ptr, double x) const {
    if (!std::isfinite(x)) return err(ptr, "must be a finite number");
    if (!(x > 0)) return err(ptr, "must be > 0 (got " + num(x) + ")");
    return {};
  }
  Status non_negative(const std::string& ptr, double x) const {
    if (!std::isfinite(x)) return err(ptr, "must be a finite number");
    if (!(x >= 0)) return err(ptr, "must be >= 0 (got " + num(x) + ")");
    return {};
  }
  Status finite(const std::string& ptr, double x) const {
    if (!std::isfinite(x)) return err(ptr, "must be a finite number");
    return {};
  }
  Status in_range(const std::string& ptr, double x, double lo, double hi) const {
    if (!std::isfinite(x)) return err(ptr, "must be a finite number");
    if (!(x >= lo && x <= hi)) return err(ptr, "must be in [" + num(lo) + ", " + num(hi) + "] (got " + num(x) + ")");
    return {};
  }
  Status int_range(const std::string& ptr, int x, int lo, int hi) const {
    if (x < lo || x > hi)
      return err(ptr, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
                          std::to_string(x) + ")");
    return {};
  }
  Status color(const std::string& ptr, const glm::dvec3& c) const {
    for (int i = 0; i < 3; ++i) HERITAGE_TRY(in_range(ptr + "/" + std::to_string(i), c[i], 0.0, 1.0));
    return {};
  }
  Status vec(const std::string& ptr, const glm::dvec3& v) const {
    for (int i = 0; i < 3; ++i) HERITAGE_TRY(finite(ptr + "/" + std::to_string(i), v[i]));
    return {};
  }

 private:
  std::string file_;
  const KeyAliases* aliases_;
};

Status check_contact(const Checker& c, const std::string& p, const ContactParams& k) {
  HERITAGE_TRY(c.positive(p + "/stiffness_N_per_m", k.stiffness_N_per_m));
  HERITAGE_TRY(c.non_negative(p + "/damping_Ns_per_m", k.damping_Ns_per_m));
  HERITAGE_TRY(c.non_negative(p + "/friction_coefficient", k.friction_coefficient));
  HERITAGE_TRY(c.positive(p + "/friction_velocity_m_per_s", k.friction_velocity_m_per_s));
  HERITAGE_TRY(c.positive(p + "/ramp_time_s", k.ramp_time_s));
  return {};
}

Status check_puncture(const Checker& c, const std::string& u, const PunctureParams& q) {
  HERITAGE_TRY(c.positive(u + "/alpha_N_per_m_pow_beta", q.alpha_N_per_m_pow_beta));
  HERITAGE_TRY(c.in_range(u + "/beta", q.beta, 0.1, 10.0));
  HERITAGE_TRY(c.positive(u + "/yield_force_N", q.yield_force_N));
  HERITAGE_TRY(c.non_negative(u + "/drop_force_N", q.drop_force_N));
  if (q.drop_force_N > q.yield_force_N)
    return c.err(u + "/drop_force_N", "must not exceed yield_force_N (Eq. 5: F2 = F_yield - dF >= 0)");
  HERITAGE_TRY(c.non_negative(u + "/drop_time_s", q.drop_time_s));
  HERITAGE_TRY(c.non_negative(u + "/friction_coefficient", q.friction_coefficient));
  HERITAGE_TRY(c.non_negative(u + "/grip_normal_force_N", q.grip_normal_force_N));
  HERITAGE_TRY(c.positive(u + "/grip_stiffness_N_per_m", q.grip_stiffness_N_per_m));
  HERITAGE_TRY(c.non_negative(u + "/lateral_stiffness_N_per_m", q.lateral_stiffness_N_per_m));
  HERITAGE_TRY(c.non_negative(u + "/lateral_damping_Ns_per_m", q.lateral_damping_Ns_per_m));
  HERITAGE_TRY(c.non_negative(u + "/lateral_max_force_N", q.lateral_max_force_N));
  HERITAGE_TRY(c.non_negative(u + "/hole_radius_m", q.hole_radius_m));
  HERITAGE_TRY(c.non_negative(u + "/exit_hysteresis_m", q.exit_hysteresis_m));
  HERITAGE_TRY(c.int_range(u + "/max_holes", q.max_holes, 1, 1000000));
  return {};
}

Status check_shading(const Checker& c, const std::string& p, const Shading& s) {
  if (const auto* ct = std::get_if<CookTorranceShading>(&s)) {
    HERITAGE_TRY(c.color(p + "/base_color_linear", ct->base_color_linear));
    HERITAGE_TRY(c.in_range(p + "/roughness", ct->roughness, 0.045, 1.0));  // FACTS.md: >= 0.045 in fp32
    HERITAGE_TRY(c.in_range(p + "/f0", ct->f0, 0.0, 1.0));
    HERITAGE_TRY(c.in_range(p + "/metallic", ct->metallic, 0.0, 1.0));
  } else if (const auto* kk = std::get_if<KajiyaKayShading>(&s)) {
    HERITAGE_TRY(c.color(p + "/thread_color_linear", kk->thread_color_linear));
    HERITAGE_TRY(c.in_range(p + "/ambient", kk->ambient, 0.0, 1.0));
    HERITAGE_TRY(c.in_range(p + "/diffuse", kk->diffuse, 0.0, 1.0));
    HERITAGE_TRY(c.in_range(p + "/specular", kk->specular, 0.0, 1.0));
    HERITAGE_TRY(c.in_range(p + "/exponent", kk->exponent, 1e-3, 1e4));
  } else if (const auto* bp = std::get_if<BlinnPhongShading>(&s)) {
    HERITAGE_TRY(c.color(p + "/diffuse_color_linear", bp->diffuse_color_linear));
    HERITAGE_TRY(c.in_range(p + "/specular", bp->specular, 0.0, 1.0));
    HERITAGE_TRY(c.in_range(p + "/shininess", bp->shininess, 1e-3, 1e4));
  }
  return {};
}

Status check_material_ref(const Checker& c, const Scene& s, const std::string& ptr, const std::string& name,
                          const char* what, const MaterialKind* kind) {
  if (name.empty()) return c.err(ptr, std::string("must name the ") + what + "'s material");
  const Material* m = s.find_material(name);
  if (!m) return c.err(ptr, "names material \"" + name + "\", which /materials does not define");
  if (kind && m->kind != *kind)
    return c.err(ptr, "material \"" + name + "\" must be " + (*kind == MaterialKind::rigid ? "rigid" : "soft") +
                          " for the " + what);
  return {};
}

Status check_vase(const Checker& c, const Scene& s, const VaseSpec& v) {
  const std::string p = "/objects/vase";
  const MaterialKind rigid = MaterialKind::rigid;
  HERITAGE_TRY(check_material_ref(c, s, p + "/material", v.material, "vase", &rigid));
  HERITAGE_TRY(c.vec(p + "/base_center_m", v.base_center_m));
  if (v.profile.size() < 2) return c.err(p + "/profile_m", "needs at least 2 [radius, height] points");
  if (v.profile.size() > 4096) return c.err(p + "/profile_m", "has more than 4096 points");
  for (std::size_t i = 0; i < v.profile.size(); ++i) {
    const std::string e = p + "/profile_m/" + std::to_string(i);
    HERITAGE_TRY(c.positive(e + "/0", v.profile[i].radius_m));
    HERITAGE_TRY(c.finite(e + "/1", v.profile[i].height_m));
    if (i == 0 && v.profile[i].height_m < 0) return c.err(e + "/1", "the first height must be >= 0 (the base)");
    if (i > 0 && !(v.profile[i].height_m > v.profile[i - 1].height_m))
      return c.err(e + "/1", "heights must increase strictly from base to rim");
  }
  HERITAGE_TRY(c.int_range(p + "/profile_samples", v.profile_samples, 2, 65536));
  HERITAGE_TRY(c.in_range(p + "/angular_velocity_rad_per_s", v.angular_velocity_rad_per_s, -100.0, 100.0));
  return check_contact(c, p + "/contact", v.contact);
}

Status check_hoop(const Checker& c, const Scene& s, const HoopSpec& h) {
  const std::string p = "/objects/hoop";
  const MaterialKind soft = MaterialKind::soft;
  HERITAGE_TRY(check_material_ref(c, s, p + "/fabric_material", h.fabric_material, "fabric", &soft));
  if (!h.ring_material.empty())
    HERITAGE_TRY(check_material_ref(c, s, p + "/ring_material", h.ring_material, "hoop ring", nullptr));
  HERITAGE_TRY(c.vec(p + "/center_m", h.center_m));
  HERITAGE_TRY(c.positive(p + "/radius_m", h.radius_m));
  HERITAGE_TRY(c.finite(p + "/thread_direction_rad", h.thread_direction_rad));
  const std::string f = p + "/fabric";
  HERITAGE_TRY(c.int_range(f + "/grid_nodes", h.fabric.grid_nodes, 3, 1025));
  HERITAGE_TRY(c.positive(f + "/tension_N_per_m", h.fabric.tension_N_per_m));
  HERITAGE_TRY(c.positive(f + "/damping_Ns_per_m3", h.fabric.damping_Ns_per_m3));
  HERITAGE_TRY(c.int_range(f + "/solver_sweeps", h.fabric.solver_sweeps, 1, 100));
  return check_puncture(c, p + "/puncture", h.puncture);
}

Status check_tool(const Checker& c, const ToolSpec& t) {
  const std::string p = "/objects/tool";
  HERITAGE_TRY(c.positive(p + "/tip_radius_m", t.tip_radius_m));
  HERITAGE_TRY(c.positive(p + "/length_m", t.length_m));
  HERITAGE_TRY(c.positive(p + "/max_force_N", t.max_force_N));
  return {};
}

Status check_glazing(const Checker& c, const Scene& s, const GlazingTaskSpec& g) {
  const std::string p = "/tasks/glazing";
  HERITAGE_TRY(check_material_ref(c, s, p + "/glaze_material", g.glaze_material, "glaze", nullptr));
  HERITAGE_TRY(c.int_range(p + "/map_width", g.map_width, 4, 4096));
  HERITAGE_TRY(c.int_range(p + "/map_height", g.map_height, 4, 4096));
  HERITAGE_TRY(c.in_range(p + "/target_band_begin", g.target_band_begin, 0.0, 1.0));
  HERITAGE_TRY(c.in_range(p + "/target_band_end", g.target_band_end, 0.0, 1.0));
  if (!(g.target_band_end > g.target_band_begin))
    return c.err(p + "/target_band_end", "must be greater than target_band_begin");
  HERITAGE_TRY(c.finite(p + "/target_distance_m", g.target_distance_m));
  HERITAGE_TRY(c.positive(p + "/distance_sigma_m", g.distance_sigma_m));
  HERITAGE_TRY(c.positive(p + "/deposition_rate_m_per_s", g.deposition_rate_m_per_s));
  HERITAGE_TRY(c.in_range(p + "/deposition_period_s", g.deposition_period_s, 0.0, 0.1));
  HERITAGE_TRY(c.positive(p + "/target_thickness_m", g.target_thickness_m));
  HERITAGE_TRY(c.in_range(p + "/coverage_threshold_fraction", g.coverage_threshold_fraction, 1e-6, 10.0));
  HERITAGE_TRY(c.in_range(p + "/completion_coverage_fraction", g.completion_coverage_fraction, 1e-6, 1.0));
  HERITAGE_TRY(c.positive(p + "/uniformity_tolerance_fraction", g.uniformity_tolerance_fraction));
  HERITAGE_TRY(c.positive(p + "/time_limit_s", g.time_limit_s));
  return {};
}

Status check_embroidery(const Checker& c, const Scene& s, const EmbroideryTaskSpec& e) {
  const std::string p = "/tasks/embroidery";
  HERITAGE_TRY(c.int_range(p + "/stitch_count", e.stitch_count, 1, 10000));
  HERITAGE_TRY(c.positive(p + "/spacing_m", e.spacing_m));
  HERITAGE_TRY(c.positive(p + "/line_separation_m", e.line_separation_m));
  HERITAGE_TRY(c.finite(p + "/center_offset_m/0", e.center_offset_m.x));
  HERITAGE_TRY(c.finite(p + "/center_offset_m/1", e.center_offset_m.y));
  HERITAGE_TRY(c.finite(p + "/direction_rad", e.direction_rad));
  HERITAGE_TRY(c.positive(p + "/tolerance_m", e.tolerance_m));
  HERITAGE_TRY(c.positive(p + "/time_limit_s", e.time_limit_s));
  if (s.hoop) {
    // The stencil's corners must lie on the fabric, inside the hoop.
    const double half_len = 0.5 * (e.stitch_count - 1) * e.spacing_m;
    const double half_sep = 0.5 * e.line_separation_m;
    const double reach = std::hypot(e.center_offset_m.x, e.center_offset_m.y) + std::hypot(half_len, half_sep);
    if (!(reach < s.hoop->radius_m))
      return c.err(p + "/stitch_count", "the stencil (" + Checker::num(2 * half_len * 1e3) + " mm by " +
                                            Checker::num(e.line_separation_m * 1e3) +
                                            " mm) extends beyond the hoop's radius of " +
                                            Checker::num(s.hoop->radius_m * 1e3) + " mm");
  }
  return {};
}

}  // namespace

Status validate_scene(const Scene& s, const KeyAliases* aliases) {
  const Checker c(s.source_file, aliases);
  if (s.name.empty()) return c.err("/name", "must not be empty");
  std::set<std::string> names;
  for (const Material& m : s.materials) {
    const std::string p = "/materials/" + escape(m.name);
    if (m.name.empty()) return c.err("/materials", "a material has an empty name");
    if (!names.insert(m.name).second) return c.err(p, "is defined twice");
    HERITAGE_TRY(check_shading(c, p + "/shading", m.shading));
    if (!s.effects.has(shading_effect(m.shading)))
      return c.err(p + "/shading/model", "uses " + std::string(effect_name(shading_effect(m.shading))) +
                                             ", which /effects does not name");
  }
  for (Effect e : {Effect::shading_cook_torrance, Effect::shading_kajiya_kay, Effect::shading_blinn_phong}) {
    if (!s.effects.has(e)) continue;
    bool used = false;
    for (const Material& m : s.materials) used = used || shading_effect(m.shading) == e;
    if (!used) return c.err("/effects", std::string(effect_name(e)) + " is named but no material uses it");
  }
  auto needs = [&](Effect e, bool present, const char* what) -> Status {
    if (s.effects.has(e) && !present)
      return c.err("/effects", std::string(effect_name(e)) + " needs " + what + ", which the scene lacks");
    return {};
  };
  HERITAGE_TRY(needs(Effect::rigid_contact, s.vase.has_value(), "/objects/vase"));
  HERITAGE_TRY(needs(Effect::glaze_deposition, s.vase.has_value(), "/objects/vase"));
  HERITAGE_TRY(needs(Effect::glaze_deposition, s.glazing.has_value(), "/tasks/glazing (its map and rates)"));
  HERITAGE_TRY(needs(Effect::puncture, s.hoop.has_value(), "/objects/hoop"));
  HERITAGE_TRY(needs(Effect::fabric_deformation, s.hoop.has_value(), "/objects/hoop"));
  if (s.glazing && !s.effects.has(Effect::glaze_deposition))
    return c.err("/tasks/glazing", "the glazing task needs the glaze_deposition effect in /effects");
  if (s.embroidery && !s.effects.has(Effect::puncture))
    return c.err("/tasks/embroidery", "the embroidery task needs the puncture effect in /effects");
  if (s.embroidery && !s.hoop) return c.err("/tasks/embroidery", "the embroidery task needs /objects/hoop");
  if (s.vase) HERITAGE_TRY(check_vase(c, s, *s.vase));
  if (s.hoop) HERITAGE_TRY(check_hoop(c, s, *s.hoop));
  HERITAGE_TRY(check_tool(c, s.tool));
  if (s.glazing) HERITAGE_TRY(check_glazing(c, s, *s.glazing));
  if (s.embroidery) HERITAGE_TRY(check_embroidery(c, s, *s.embroidery));
  if (s.event_capacity < 1 || s.event_capacity > 1000000)
    return c.err("/event_capacity", "must be an integer in [1, 1000000]");
  return {};
}

Status validate_scene(const Scene& scene) { return validate_scene(scene, nullptr); }

Status validate_contact(const ContactParams& contact, const std::string& file, const std::string& pointer,
                        const KeyAliases* aliases) {
  return check_contact(Checker(file, aliases), pointer, contact);
}

Status validate_puncture(const PunctureParams& puncture, const std::string& file, const std::string& pointer,
                         const KeyAliases* aliases) {
  return check_puncture(Checker(file, aliases), pointer, puncture);
}

}  // namespace heritage::engine
