// Internal to engine/scene: validation with the file's own key names. When a
// scene file gives a quantity in mm, the error should name the key the user
// wrote, not its SI twin; KeyAliases maps one to the other.
#pragma once

#include <string>

#include "common/json_reader.hpp"
#include "engine/scene/scene.hpp"

namespace heritage::engine {

using KeyAliases = common::KeyAliases;  // SI JSON pointer -> pointer the file used

common::Status validate_scene(const Scene& scene, const KeyAliases* aliases);

}  // namespace heritage::engine
