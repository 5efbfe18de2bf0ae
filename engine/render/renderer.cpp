#include "engine/render/renderer.hpp"

#include <glm/gtc/matrix_inverse.hpp>

namespace heritage::render {

common::Result<std::unique_ptr<Renderer>> Renderer::create(const RenderScene& scene, bool with_linear_variants) {
  std::unique_ptr<Renderer> r(new Renderer());
  for (const RenderMaterial& m : scene.materials) {
    Material g;
    g.shading = m.shading;
    g.features = m.features();
    if (m.albedo_map) g.albedo = upload_srgb_texture(*m.albedo_map);
    if (m.thread_map) g.thread = upload_thread_map(*m.thread_map);
    r->materials_.push_back(std::move(g));
  }
  for (const RenderObject& o : scene.objects) {
    Object g;
    g.mesh = std::make_unique<GpuMesh>(o.mesh);
    g.model = o.model;
    g.material = o.material;
    g.role = o.role;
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
    set_material_uniforms(p, m.shading);
    if (m.features.albedo_map) {
      glBindTextureUnit(0, m.albedo.get());
      p.set("u_albedo_map", 0);
    }
    if (m.features.thread_map) {
      glBindTextureUnit(1, m.thread.get());
      p.set("u_thread_map", 1);
    }
    o.mesh->draw();
  }
  if (options.timed) timer_.end();
  glBindVertexArray(0);
  return {};
}

void Renderer::update_fabric(const Mesh& fabric_mesh) {
  for (Object& o : objects_)
    if (o.role == ObjectRole::fabric) o.mesh->update_vertices(fabric_mesh.vertices);
}

}  // namespace heritage::render
