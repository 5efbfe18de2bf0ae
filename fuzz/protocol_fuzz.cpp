// The protocol loader (study/protocol): arbitrary bytes as a protocol file
// in protocols/ (so that the seeds' scene references resolve), then, for a
// protocol it accepts, what a session does with it next: each task's scene
// with the protocol applied, under every shader override the protocol names.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "study/protocol/loader.hpp"
#include "study/protocol/scene_overrides.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace heritage;
  static const std::string kFile = "fuzz-protocol.json";
  auto protocol = study::parse_protocol(fuzz::as_text(data, size), kFile, HERITAGE_SOURCE_DIR "/protocols");
  if (!protocol.ok()) {
    fuzz::expect_bad_input(protocol.error(), kFile);
    return 0;
  }
  for (const auto& task : protocol->tasks) {
    auto scene = study::scene_for_task(*protocol, task, std::nullopt);
    if (!scene.ok()) fuzz::expect_clean_refusal(scene.error());
    for (const auto& ov : protocol->overrides) {
      const std::optional<std::string> shader =
          ov.shader ? std::optional<std::string>(engine::to_string(*ov.shader)) : std::nullopt;
      auto overridden = study::scene_for_task(*protocol, task, shader);
      if (!overridden.ok()) fuzz::expect_clean_refusal(overridden.error());
    }
  }
  return 0;
}
