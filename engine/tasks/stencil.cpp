#include "engine/tasks/stencil.hpp"

#include <cmath>

namespace heritage::engine::tasks {

std::vector<StencilTarget> make_stencil(const HoopSpec& hoop, const EmbroideryTaskSpec& task) {
  const glm::dvec2 along{std::cos(task.direction_rad), std::sin(task.direction_rad)};
  const glm::dvec2 across{-along.y, along.x};
  const glm::dvec3 across3{across.x, 0.0, across.y};
  std::vector<StencilTarget> out;
  out.reserve(static_cast<std::size_t>(2 * task.stitch_count));
  for (int k = 0; k < task.stitch_count; ++k) {
    const double s = (k - 0.5 * (task.stitch_count - 1)) * task.spacing_m;
    for (int line = 0; line < 2; ++line) {
      const double o = (line == 0 ? -0.5 : 0.5) * task.line_separation_m;
      const glm::dvec2 plane = task.center_offset_m + s * along + o * across;
      StencilTarget t;
      t.plane_m = plane;
      t.position_m = {hoop.center_m.x + plane.x, hoop.center_m.y, hoop.center_m.z + plane.y};
      t.stitch_direction = across3;
      t.stitch = k;
      t.line = line;
      out.push_back(t);
    }
  }
  return out;
}

}  // namespace heritage::engine::tasks
