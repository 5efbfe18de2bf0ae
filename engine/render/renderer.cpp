#include "engine/render/renderer.hpp"

#include <glm/gtc/matrix_inverse.hpp>

#include <algorithm>

#include "engine/render/tool_mesh.hpp"

namespace heritage::render {

common::Result<std::unique_ptr<Renderer>> Renderer::create(const RenderScene& scene, bool with_linear_variants) {
  std::unique_ptr<Renderer> r(new Renderer());
  for (const RenderMaterial& m : scene.materials) {
    Material g;
    g.shading = m.shading;
    g.features = m.features();
    if (m.albedo_map) g.albedo = upload_srgb_texture(*m.albedo_map);
    if (m.thread_map) g.thread = upload_thread_map(*m.thread_map, scene.thread_map_format);
    if (m.glaze) {
      g.glaze = upload_glaze_map(m.glaze->width, m.glaze->height, m.glaze->thickness_m);
      g.glaze_layer = m.glaze->layer;
      g.glaze_width = m.glaze->width;
      g.glaze_height = m.glaze->height;
    }
    r->materials_.push_back(std::move(g));
  }
  r->tool_tilt_rad_ = scene.tool_tilt_rad;
  r->vase_base_center_m_ = scene.vase_base_center_m;
  r->hoop_ = scene.hoop;
  r->fabric_resolution_ = scene.fabric_resolution;
  r->thread_decode_ = thread_code_decode(scene.thread_map_format);
  for (const RenderObject& o : scene.objects) {
    Object g;
    g.mesh = std::make_unique<GpuMesh>(o.mesh);
    g.model = o.model;
    g.material = o.material;
    g.role = o.role;
    if (o.role == ObjectRole::fabric) r->fabric_vertices_ = o.mesh.vertices;
    r->objects_.push_back(std::move(g));
  }
  // Compile what the materials use, now, so a missing variant is an error at
  // load time rather than a stall in the first frame.
  for (const Material& m : r->materials_) {
    auto p = r->shaders_.get(make_variant(model_of(m.shading), m.features, false));
    HERITAGE_TRY(p);
    if (with_linear_variants) {
      auto q = r->shaders_.get(make_variant(model_of(m.shading), m.features, true));
      HERITAGE_TRY(q);
    }
  }
  return r;
}

common::Status Renderer::draw(const CameraView& camera, const LightSetup& light, const DrawOptions& options) {
  if (options.clear) {
    glClearColor(options.background_linear.r, options.background_linear.g, options.background_linear.b, 1.0f);
    if (!options.linear_output) {
      // The shaders write sRGB codes, so the clear colour must be one too.
      glClearColor(brdf::srgb_encode_channel(options.background_linear.r),
                   brdf::srgb_encode_channel(options.background_linear.g),
                   brdf::srgb_encode_channel(options.background_linear.b), 1.0f);
    }
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);  // fabric and the vase's mouth are two-sided
  if (options.timed) timer_.begin();
  const glm::mat4 view_projection = camera.projection * camera.view;
  for (const Object& o : objects_) {
    const Material& m = materials_[o.material];
    auto program = shaders_.get(make_variant(model_of(m.shading), m.features, options.linear_output));
    if (!program.ok()) {
      if (options.timed) timer_.end();
      return program.error();
    }
    const ShaderProgram& p = **program;
    p.use();
    p.set("u_model", o.model);
    p.set("u_normal_matrix", glm::inverseTranspose(glm::mat3(o.model)));
    p.set("u_view_projection", view_projection);
    p.set("u_camera_position_world", camera.eye_position_m);
    set_light_uniforms(p, light);
    set_material_uniforms(p, m.shading, light);
    if (m.features.albedo_map) {
      glBindTextureUnit(0, m.albedo.get());
      p.set("u_albedo_map", 0);
    }
    if (m.features.thread_map) {
      glBindTextureUnit(1, m.thread.get());
      p.set("u_thread_map", 1);
      p.set("u_thread_code_decode", thread_decode_);
    }
    if (p.variant().has(ShaderVariant::kGlazeMap)) {
      glBindTextureUnit(2, m.glaze.get());
      p.set("u_glaze_map", 2);
      set_glaze_uniforms(p, m.glaze_layer);
    }
    o.mesh->draw();
  }
  if (options.timed) timer_.end();
  glBindVertexArray(0);
  return {};
}

void Renderer::update(const engine::Snapshot& snapshot) {
  const glm::mat4 tool = tool_model_matrix(snapshot.tool_m, tool_tilt_rad_);
  const glm::mat4 vase = vase_model_matrix(vase_base_center_m_, snapshot.vase_angle_rad);
  for (Object& o : objects_) {
    if (o.role == ObjectRole::tool) o.model = tool;
    else if (o.role == ObjectRole::vase || o.role == ObjectRole::turntable) o.model = vase;
  }

  const std::span<const float> field = snapshot.fabric_displacement_m;
  if (hoop_ && snapshot.fabric_nodes_per_side > 0 && !fabric_vertices_.empty() &&
      !std::equal(field.begin(), field.end(), drawn_displacement_m_.begin(), drawn_displacement_m_.end())) {
    displace_fabric_vertices(*hoop_, fabric_resolution_, FabricDisplacement{snapshot.fabric_nodes_per_side, field},
                             fabric_heights_, fabric_vertices_);
    for (Object& o : objects_)
      if (o.role == ObjectRole::fabric) o.mesh->update_vertices(fabric_vertices_);
    drawn_displacement_m_.assign(field.begin(), field.end());  // allocates on the first call only
  }

  if (snapshot.glaze_width > 0) {
    for (Material& m : materials_) {
      if (!m.features.glaze_map) continue;
      CHECK_EQ(snapshot.glaze_width, m.glaze_width);
      CHECK_EQ(snapshot.glaze_height, m.glaze_height);
      update_glaze_map(m.glaze, m.glaze_width, m.glaze_height, snapshot.glaze_thickness_m);
    }
  }
}

void Renderer::update_fabric(const Mesh& fabric_mesh) {
  for (Object& o : objects_)
    if (o.role == ObjectRole::fabric) o.mesh->update_vertices(fabric_mesh.vertices);
  fabric_vertices_ = fabric_mesh.vertices;
  drawn_displacement_m_.clear();  // unknown: the next update() redisplaces
}

}  // namespace heritage::render
