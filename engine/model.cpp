#include "engine/model.hpp"

namespace heritage::engine {

common::Result<Model> Model::build(const Scene& scene) {
  HERITAGE_TRY(validate_scene(scene));
  Model m;
  m.scene_ = scene;
  m.effects_ = scene.effects;
  const EffectSet e = scene.effects;
  if (e.has(Effect::rigid_contact) || e.has(Effect::glaze_deposition))
    m.vase_ = EffectSlot<physics::VaseSurface>(physics::VaseSurface::build(*scene.vase));
  if (e.has(Effect::fabric_deformation)) m.fabric_ = EffectSlot<physics::FabricGrid>(physics::FabricGrid::build(*scene.hoop));
  if (e.has(Effect::glaze_deposition))
    m.glaze_ = EffectSlot<physics::GlazeMap>(physics::GlazeMap::build(*m.vase_, *scene.glazing, scene.tool.tip_radius_m));
  if (scene.embroidery)
    m.stencil_ = EffectSlot<std::vector<tasks::StencilTarget>>(tasks::make_stencil(*scene.hoop, *scene.embroidery));
  return m;
}

std::size_t Model::memory_bytes() const {
  std::size_t n = sizeof(*this);
  if (vase_) n += vase_->memory_bytes();
  if (fabric_) n += fabric_->memory_bytes();
  if (glaze_) n += glaze_->memory_bytes();
  if (stencil_) n += sizeof(*stencil_) + stencil_->capacity() * sizeof(tasks::StencilTarget);
  return n;
}

}  // namespace heritage::engine
