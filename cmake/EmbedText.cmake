# heritage_embed_text(): compiles text files into a C++ source as raw string
# literals, so the binary needs no source tree at run time (the study store's
# SQL migrations, the renderer's GLSL shaders).
#
#   heritage_embed_text(GLOB <pattern> DELIMITER <d> TEMPLATE <in> OUTPUT <out> VARIABLE <name>)
#
# Every file matching GLOB, sorted by path, becomes one line
#   {"<file name>", R"<d>(<contents>)<d>"},
# of the variable <name>, which configure_file(<in> <out> @ONLY) substitutes
# for @<name>@ in the template. <d> must not occur in any file as `)<d>"`.
# The glob is re-checked at build time (CONFIGURE_DEPENDS) and every file is
# a configure dependency, so adding, removing or editing one regenerates
# <out>. Call it from the CMakeLists.txt that owns the template.
include_guard(GLOBAL)

function(heritage_embed_text)
  cmake_parse_arguments(ARG "" "GLOB;DELIMITER;TEMPLATE;OUTPUT;VARIABLE" "" ${ARGN})
  foreach(required GLOB DELIMITER TEMPLATE OUTPUT VARIABLE)
    if(NOT ARG_${required})
      message(FATAL_ERROR "heritage_embed_text: ${required} is required")
    endif()
  endforeach()
  file(GLOB files CONFIGURE_DEPENDS ${ARG_GLOB})
  list(SORT files)
  set(entries "")
  foreach(f ${files})
    get_filename_component(fname ${f} NAME)
    file(READ ${f} text)
    string(APPEND entries "  {\"${fname}\", R\"${ARG_DELIMITER}(${text})${ARG_DELIMITER}\"},\n")
  endforeach()
  set(${ARG_VARIABLE} "${entries}")
  configure_file(${ARG_TEMPLATE} ${ARG_OUTPUT} @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${files})
endfunction()
