// The scene loader (engine/scene): arbitrary bytes as a scene file. A scene
// it accepts must round-trip through the canonical writer (scene.hpp:
// scene_to_json's output parses back to the same document).
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/scene/scene.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace heritage;
  static const std::string kFile = "fuzz-scene.json";
  auto scene = engine::parse_scene_text(fuzz::as_text(data, size), kFile);
  if (!scene.ok()) {
    fuzz::expect_bad_input(scene.error(), kFile);
    return 0;
  }
  const nlohmann::json written = engine::scene_to_json(*scene);
  auto again = engine::parse_scene(written, kFile);
  if (!again.ok()) fuzz::violated("scene_to_json's output parses back", again.error().message());
  if (engine::scene_to_json(*again) != written) fuzz::violated("a scene round-trips", written.dump());
  return 0;
}
