# The `heritage` executable. Each *_commands.cpp registers one module's
# subcommands; main.cpp calls each registration function.
file(GLOB heritage_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(heritage ${heritage_cli_sources})
target_link_libraries(heritage PRIVATE heritage_study heritage_engine heritage_common CLI11::CLI11)
if(TARGET heritage_analysis)
  target_link_libraries(heritage PRIVATE heritage_analysis)
  target_compile_definitions(heritage PRIVATE HERITAGE_HAVE_ANALYSIS=1)
endif()
if(TARGET heritage_render)
  target_link_libraries(heritage PRIVATE heritage_render)
endif()
set_target_properties(heritage PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
