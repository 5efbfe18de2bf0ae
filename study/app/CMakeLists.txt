# heritage_app: the interactive session (`heritage session run`): participant
# window, experimenter console, the live engine on the haptic servo thread.
add_library(heritage_app STATIC
  live_engine.cpp
  hand_devices.cpp
  mouse_control.cpp
  task_view.cpp
  imgui_layer.cpp
  xr_display.cpp
  window_input.cpp
  frame_timing.cpp
  screenshots.cpp
  device_link.cpp
  session_controller.cpp
  headset.cpp
  participant_view.cpp
  console_view.cpp
  session_app.cpp)
target_include_directories(heritage_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_app PUBLIC heritage_study heritage_render heritage_imgui PRIVATE heritage_warnings)
target_link_libraries(heritage_app PRIVATE PkgConfig::OPENXR X11::X11 glfw)
if(TARGET heritage_app_ui)
  target_link_libraries(heritage_app PUBLIC heritage_app_ui)
endif()
