// The satin-stitch stencil: target puncture points on two parallel lines in
// the fabric plane, in stitching order (stitch k: line 0 then line 1). Count,
// spacing and separation come from the scene (and protocol overrides). The
// renderer draws thread segments between each stitch's two targets.
#pragma once

#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "engine/scene/scene.hpp"

namespace heritage::engine::tasks {

struct StencilTarget {
  glm::dvec3 position_m{0.0};          // [m] scene frame, on the undeformed fabric
  glm::dvec2 plane_m{0.0};             // [m] fabric-plane (x, z) relative to the hoop centre
  glm::dvec3 stitch_direction{1, 0, 0};  // unit, from this stitch's line-0 target to its line-1 target
  int stitch = 0;                      // stitch number
  int line = 0;                        // 0 or 1
};

std::vector<StencilTarget> make_stencil(const HoopSpec& hoop, const EmbroideryTaskSpec& task);

}  // namespace heritage::engine::tasks
