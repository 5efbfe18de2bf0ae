#include "engine/render/render_scene.hpp"

#include <algorithm>

#include "engine/render/tool_mesh.hpp"
#include "engine/tasks/stencil.hpp"

namespace heritage::render {

MaterialShading shading_from_scene(const engine::Shading& shading) {
  if (const auto* ct = std::get_if<engine::CookTorranceShading>(&shading)) {
    brdf::CookTorrance m;
    const glm::vec3 base(ct->base_color_linear);
    const float metallic = static_cast<float>(ct->metallic);
    // Metals reflect their colour and have no diffuse body.
    m.albedo = base * (1.0f - metallic);
    m.f0 = glm::mix(glm::vec3(static_cast<float>(ct->f0)), base, metallic);
    m.perceptual_roughness = static_cast<float>(ct->roughness);
    return m;
  }
  if (const auto* kk = std::get_if<engine::KajiyaKayShading>(&shading)) {
    brdf::KajiyaKay m;
    m.color = glm::vec3(kk->thread_color_linear);
    // Silk's sheen carries some of the dye: a tinted white.
    m.specular_color = glm::mix(glm::vec3(1.0f), m.color, 0.6f);
    m.k_a = static_cast<float>(kk->ambient);
    m.k_d = static_cast<float>(kk->diffuse);
    m.k_s = static_cast<float>(kk->specular);
    m.p = static_cast<float>(kk->exponent);
    return m;
  }
  const auto& bp = std::get<engine::BlinnPhongShading>(shading);
  brdf::BlinnPhong m;
  m.color = glm::vec3(bp.diffuse_color_linear);
  m.specular_color = glm::vec3(1.0f);
  m.k_a = 0.05f;
  m.k_d = 0.6f;
  m.k_s = static_cast<float>(bp.specular);
  m.shininess = static_cast<float>(bp.shininess);
  return m;
}

namespace {

std::vector<ShadingModel> allowed_models(const engine::Scene& scene, const RenderSceneOptions& options) {
  if (options.shader_override) return {*options.shader_override};
  std::vector<ShadingModel> out;
  const engine::EffectSet s = scene.effects.shading();
  if (s.has(engine::Effect::shading_cook_torrance)) out.push_back(ShadingModel::cook_torrance);
  if (s.has(engine::Effect::shading_kajiya_kay)) out.push_back(ShadingModel::kajiya_kay);
  if (s.has(engine::Effect::shading_blinn_phong)) out.push_back(ShadingModel::blinn_phong);
  if (out.empty()) out.push_back(ShadingModel::cook_torrance);
  return out;
}

// Keeps a material in its own model when the scene allows it, else the first
// allowed one (Cook-Torrance when present: tools are dielectrics and metals).
MaterialShading restrict(const MaterialShading& m, const std::vector<ShadingModel>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), model_of(m)) != allowed.end()) return m;
  return convert_shading(m, allowed.front());
}

std::size_t add_material(RenderScene& rs, RenderMaterial m) {
  m.shading = restrict(m.shading, rs.allowed_models);
  rs.materials.push_back(std::move(m));
  return rs.materials.size() - 1;
}

std::size_t add_scene_material(RenderScene& rs, const engine::Scene& scene, const std::string& name) {
  for (std::size_t i = 0; i < rs.materials.size(); ++i)
    if (rs.materials[i].name == name) return i;
  const engine::Material* mat = scene.find_material(name);
  RenderMaterial m;
  m.name = name;
  m.shading = mat ? shading_from_scene(mat->shading) : MaterialShading{brdf::CookTorrance{}};
  return add_material(rs, std::move(m));
}

}  // namespace

RenderScene build_render_scene(const engine::Scene& scene, const SceneDynamics& dynamics,
                               const RenderSceneOptions& options) {
  RenderScene rs;
  rs.allowed_models = allowed_models(scene, options);
  glm::dvec3 tool_rest(0.0);
  double tool_tilt = 0.35;

  if (scene.vase) {
    const engine::VaseSpec& vase = *scene.vase;
    rs.has_vase = true;
    // The glaze material, when the glazing task names one, is the cobalt the
    // pattern is painted in; the body is the vase's own material.
    glm::vec3 cobalt(0.02f, 0.05f, 0.35f);
    if (scene.glazing) {
      if (const engine::Material* g = scene.find_material(scene.glazing->glaze_material)) {
        if (const auto* ct = std::get_if<engine::CookTorranceShading>(&g->shading))
          cobalt = 0.5f * glm::vec3(ct->base_color_linear);  // fired cobalt under glaze reads darker than the wet glaze
      }
    }
    const std::size_t body = add_scene_material(rs, scene, vase.material);
    // Colour lives in the map; the material's own colour becomes white.
    RenderMaterial& bm = rs.materials[body];
    glm::vec3 porcelain(0.86f, 0.88f, 0.92f);
    if (const engine::Material* m = scene.find_material(vase.material)) {
      if (const auto* ct = std::get_if<engine::CookTorranceShading>(&m->shading))
        porcelain = glm::vec3(ct->base_color_linear);
    }
    bm.albedo_map = blue_and_white_pattern(options.albedo_width, options.albedo_height, porcelain, cobalt);
    // The glaze being applied, over the pattern: its look from the glaze
    // material, a full layer at the task's target thickness.
    if (scene.glazing) {
      brdf::CookTorrance glaze_material;
      if (const engine::Material* g = scene.find_material(scene.glazing->glaze_material)) {
        const MaterialShading gs = shading_from_scene(g->shading);
        glaze_material = std::get<brdf::CookTorrance>(convert_shading(gs, ShadingModel::cook_torrance));
      }
      RenderGlaze glaze;
      glaze.layer = glaze_layer_from(glaze_material, static_cast<float>(scene.glazing->target_thickness_m));
      glaze.width = scene.glazing->map_width;
      glaze.height = scene.glazing->map_height;
      const auto texels = static_cast<std::size_t>(glaze.width) * static_cast<std::size_t>(glaze.height);
      if (dynamics.glaze_width == glaze.width && dynamics.glaze_height == glaze.height &&
          dynamics.glaze_thickness_m.size() == texels)
        glaze.thickness_m.assign(dynamics.glaze_thickness_m.begin(), dynamics.glaze_thickness_m.end());
      else
        glaze.thickness_m.assign(texels, 0.0f);
      bm.glaze = std::move(glaze);
    }
    std::visit(
        [](auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, brdf::CookTorrance>) s.albedo = glm::vec3(1.0f);
          else s.color = glm::vec3(1.0f);
        },
        bm.shading);

    RenderObject obj;
    obj.name = "vase";
    obj.role = ObjectRole::vase;
    obj.mesh = vase_mesh(vase, options.vase);
    obj.model = vase_model_matrix(vase, dynamics.vase_angle_rad);
    obj.material = body;
    rs.vase_base_center_m = vase.base_center_m;
    const Bounds b = bounds(obj.mesh);
    rs.focus_m = glm::vec3(obj.model * glm::vec4(b.center(), 1.0f));
    rs.focus_radius_m = b.radius();
    rs.objects.push_back(std::move(obj));

    brdf::CookTorrance wood;
    wood.albedo = glm::vec3(0.16f, 0.07f, 0.035f);
    wood.perceptual_roughness = 0.5f;
    RenderObject table;
    table.name = "turntable";
    table.role = ObjectRole::turntable;
    table.mesh = turntable_mesh(vase);
    table.model = vase_model_matrix(vase, dynamics.vase_angle_rad);
    table.material = add_material(rs, RenderMaterial{"turntable", wood, std::nullopt, std::nullopt, std::nullopt});
    rs.objects.push_back(std::move(table));

    // The brush rests against the belly, on the camera's side.
    float r_max = 0.0f, h_at = 0.0f;
    for (const auto& p : vase.profile)
      if (p.radius_m > r_max) {
        r_max = static_cast<float>(p.radius_m);
        h_at = static_cast<float>(p.height_m);
      }
    tool_rest = vase.base_center_m + glm::dvec3(0.35 * r_max, h_at, 1.02 * r_max);
    tool_tilt = 0.9;
  }

  if (scene.hoop) {
    const engine::HoopSpec& hoop = *scene.hoop;
    rs.has_hoop = true;
    rs.hoop = hoop;
    rs.fabric_resolution = options.fabric_resolution;
    rs.thread_map_format = options.thread_map_format;
    const std::size_t fabric = add_scene_material(rs, scene, hoop.fabric_material);
    std::vector<engine::tasks::StencilTarget> stencil;
    double spacing = 0.003;
    if (scene.embroidery) {
      stencil = engine::tasks::make_stencil(hoop, *scene.embroidery);
      spacing = scene.embroidery->spacing_m;
    }
    RenderMaterial& fm = rs.materials[fabric];
    fm.thread_map = satin_thread_map(hoop, stencil, spacing, options.thread_map_resolution);

    RenderObject obj;
    obj.name = "fabric";
    obj.role = ObjectRole::fabric;
    obj.mesh = fabric_mesh(hoop, options.fabric_resolution, dynamics.fabric);
    obj.material = fabric;
    if (!rs.has_vase) {
      rs.focus_m = glm::vec3(hoop.center_m);
      rs.focus_radius_m = static_cast<float>(hoop.radius_m) * 1.15f;
    }
    rs.objects.push_back(std::move(obj));

    RenderObject rings;
    rings.name = "hoop_rings";
    rings.role = ObjectRole::hoop_rings;
    rings.mesh = hoop_rings_mesh(hoop);
    if (!hoop.ring_material.empty()) {
      rings.material = add_scene_material(rs, scene, hoop.ring_material);
    } else {
      brdf::CookTorrance wood;
      wood.albedo = glm::vec3(0.4f, 0.25f, 0.12f);
      wood.perceptual_roughness = 0.5f;
      rings.material = add_material(rs, RenderMaterial{"hoop_rings", wood, std::nullopt, std::nullopt, std::nullopt});
    }
    rs.objects.push_back(std::move(rings));

    // The needle waits above the first target.
    if (!stencil.empty()) tool_rest = stencil.front().position_m + glm::dvec3(0.0, 0.006, 0.0);
    else tool_rest = hoop.center_m + glm::dvec3(0.0, 0.006, 0.0);
    tool_tilt = 0.35;
  }

  rs.tool_tilt_rad = tool_tilt;
  for (ToolPart& part : tool_parts(scene.tool)) {
    RenderObject obj;
    obj.name = part.name;
    obj.role = ObjectRole::tool;
    obj.mesh = std::move(part.mesh);
    obj.model = tool_model_matrix(dynamics.tool_m.value_or(tool_rest), tool_tilt);
    obj.material = add_material(rs, RenderMaterial{part.name, part.shading, std::nullopt, std::nullopt, std::nullopt});
    rs.objects.push_back(std::move(obj));
  }
  return rs;
}

}  // namespace heritage::render
