# Dear ImGui from Debian's libimgui-dev. The package ships the core as a
# shared library (pkg-config `imgui`) and the platform/renderer backends only
# as example sources under /usr/share/doc, so the two backends the session app
# needs (GLFW + OpenGL 3) are compiled here, unmodified, into
# heritage_imgui. GL functions come from libepoxy (IMGUI_IMPL_OPENGL_LOADER_CUSTOM
# with epoxy/gl.h force-included), never from ImGui's private loader, so the
# app and the renderer share one loader.
#
#   heritage_imgui_core  core only (headless tests of the UI screens)
#   heritage_imgui       core + imgui_impl_glfw + imgui_impl_opengl3
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
add_library(heritage_imgui_core INTERFACE)
target_link_libraries(heritage_imgui_core INTERFACE PkgConfig::IMGUI)

set(HERITAGE_IMGUI_BACKEND_DIR "/usr/share/doc/libimgui-dev/examples/backends"
    CACHE PATH "Where libimgui-dev installs the backend sources")
foreach(backend glfw opengl3)
  set(source "${HERITAGE_IMGUI_BACKEND_DIR}/imgui_impl_${backend}.cpp")
  if(NOT EXISTS "${source}" AND EXISTS "${source}.gz")
    # Some dpkg setups compress /usr/share/doc; unpack into the build tree.
    set(unpacked "${CMAKE_BINARY_DIR}/imgui_backends/imgui_impl_${backend}.cpp")
    if(NOT EXISTS "${unpacked}")
      file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/imgui_backends")
      execute_process(COMMAND gzip -dc "${source}.gz" OUTPUT_FILE "${unpacked}" RESULT_VARIABLE rc)
      if(NOT rc EQUAL 0)
        message(FATAL_ERROR "cannot unpack ${source}.gz")
      endif()
    endif()
    set(source "${unpacked}")
  endif()
  if(NOT EXISTS "${source}")
    message(FATAL_ERROR "libimgui-dev backend source not found: ${source} "
                        "(install libimgui-dev, or set HERITAGE_IMGUI_BACKEND_DIR)")
  endif()
  list(APPEND HERITAGE_IMGUI_BACKENDS "${source}")
endforeach()

add_library(heritage_imgui STATIC ${HERITAGE_IMGUI_BACKENDS})
target_include_directories(heritage_imgui PUBLIC /usr/include/imgui/backends)
target_compile_definitions(heritage_imgui PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(heritage_imgui PRIVATE -include epoxy/gl.h -w)  # third-party source: not ours to warn on
target_link_libraries(heritage_imgui PUBLIC heritage_imgui_core glfw PkgConfig::EPOXY)
set_target_properties(heritage_imgui PROPERTIES POSITION_INDEPENDENT_CODE ON)
