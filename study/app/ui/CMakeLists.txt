# heritage_app_ui: the participant-window screens of the session app
# (instructions, NASA-TLX, realism Likert) as Dear ImGui components. Core
# ImGui only: no backend, no GL; the app owns windows and rendering, and the
# tests drive the screens headless.
add_library(heritage_app_ui STATIC
  tlx_pair_order.cpp
  imgui_input.cpp
  screen_parts.cpp
  tlx_screen.cpp
  realism_screen.cpp
  instructions_screen.cpp)
target_include_directories(heritage_app_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_app_ui PUBLIC heritage_study heritage_imgui_core PRIVATE heritage_warnings)
