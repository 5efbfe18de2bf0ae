# heritage_render: the OpenGL 4.5 core renderer (GLFW window or offscreen EGL
# context, libepoxy loader), its GLSL shaders, the CPU BRDF references, the
# procedural meshes, stereo eye views and PNG output.
#
# The shaders in shaders/*.glsl are embedded into the library at build time as
# raw string literals, so `heritage render` needs no source tree.
include(${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake)
heritage_embed_text(GLOB ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl DELIMITER heritage_glsl
                    TEMPLATE shader_sources_embedded.cpp.in OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shader_sources_embedded.cpp
                    VARIABLE heritage_shader_entries)

add_library(heritage_render STATIC
  gl_context.cpp
  shader_sources.cpp
  shader_program.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shader_sources_embedded.cpp
  material_shading.cpp
  brdf_probe.cpp
  offscreen_target.cpp
  png_writer.cpp
  gpu_timer.cpp
  frame_time_log.cpp
  mesh.cpp
  gpu_mesh.cpp
  textures.cpp
  vase_mesh.cpp
  embroidery_mesh.cpp
  tool_mesh.cpp
  render_scene.cpp
  orbit_camera.cpp
  stereo.cpp
  eye_draw.cpp
  renderer.cpp
  offscreen_render.cpp
)
target_include_directories(heritage_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_render
  PUBLIC heritage_engine glm::glm PkgConfig::EPOXY
  PRIVATE glfw PkgConfig::EGL PNG::PNG heritage_warnings)
