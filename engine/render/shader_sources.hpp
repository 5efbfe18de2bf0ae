// The GLSL sources of engine/render/shaders/, embedded in the binary at build
// time, and how one program's stages are assembled from them for a variant:
// #version, the variant's #defines, lighting.glsl, the model's BRDF file, the
// stage file. Nothing here touches GL.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/render/shader_variant.hpp"

namespace heritage::render {

// The embedded file's text; CHECK-fails on an unknown name (a bug).
std::string_view shader_source(std::string_view file_name);
std::vector<std::string_view> shader_file_names();

struct AssembledProgram {
  std::string vertex;
  std::string fragment;
};
AssembledProgram assemble_program(ShaderVariant variant);

}  // namespace heritage::render
