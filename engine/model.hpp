// engine::Model: the immutable simulation built from a Scene. It instantiates
// exactly the effects the scene names (model.effects()); everything an effect
// needs is allocated here or in make_state(), never in step(). Build it after
// any protocol overrides have been applied to the Scene. Not thread-bound: a
// Model is read-only and may be shared by any number of States.
#pragma once

#include <cstddef>
#include <vector>

#include "common/result.hpp"
#include "engine/effect_slot.hpp"
#include "engine/physics/fabric.hpp"
#include "engine/physics/glaze_map.hpp"
#include "engine/physics/vase_surface.hpp"
#include "engine/scene/scene.hpp"
#include "engine/tasks/stencil.hpp"

namespace heritage::engine {

class Model {
 public:
  // Validates the scene (errors name scene.source_file and a JSON pointer) and
  // builds the effects it names.
  static common::Result<Model> build(const Scene& scene);

  EffectSet effects() const { return effects_; }
  bool has(Effect e) const { return effects_.has(e); }
  const Scene& scene() const { return scene_; }

  // Present only with their effect (or task); nullptr otherwise.
  const physics::VaseSurface* vase_surface() const { return vase_.get(); }  // rigid_contact or glaze_deposition
  const physics::FabricGrid* fabric() const { return fabric_.get(); }       // fabric_deformation
  const physics::GlazeMap* glaze_map() const { return glaze_.get(); }       // glaze_deposition
  const std::vector<tasks::StencilTarget>* stencil() const { return stencil_.get(); }  // embroidery task

  // The largest integration step; a longer dt (a stall) is integrated as this.
  double max_step_s() const { return 0.1; }
  std::size_t memory_bytes() const;

 private:
  Model() = default;
  Scene scene_;
  EffectSet effects_;
  EffectSlot<physics::VaseSurface> vase_;
  EffectSlot<physics::FabricGrid> fabric_;
  EffectSlot<physics::GlazeMap> glaze_;
  EffectSlot<std::vector<tasks::StencilTarget>> stencil_;
};

}  // namespace heritage::engine
