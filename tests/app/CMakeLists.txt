# The session app: its lock-free pieces and mouse mapping (unit tests) and
# `heritage session run` driven end to end with xdotool in a private Xvfb.
heritage_add_test_suite(heritage_app_tests
  SOURCES triple_buffer_test.cpp mouse_control_test.cpp live_engine_test.cpp
          x_session_driver.cpp session_e2e_test.cpp ../support/no_leak_check.cpp
          device_loss_test.cpp session_console_test.cpp
  LIBS heritage_app)
# The session controller, headless: no window, no display, no xvfb.
heritage_add_test_suite(heritage_app_controller_tests
  SOURCES session_controller_test.cpp ../support/no_leak_check.cpp
  LIBS heritage_app)

# The fake OpenHaptics runtime of the haptics tests: the multimodal arm's real
# OpenHapticsDevice path in a session.
if(TARGET heritage_fake_hd)
  add_dependencies(heritage_app_tests heritage_fake_hd)
  target_compile_definitions(heritage_app_tests PRIVATE HERITAGE_FAKE_LIBHD="$<TARGET_FILE:heritage_fake_hd>")
endif()

# The fake OpenXR runtime (a shared library the real loader loads through the
# manifest below, named by XR_RUNTIME_JSON) and the headset display's tests:
# XrDisplay in this process and `heritage session run` in a private Xvfb.
add_library(heritage_fake_openxr SHARED fake_openxr/fake_openxr.cpp)
target_include_directories(heritage_fake_openxr PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_fake_openxr PRIVATE heritage_warnings PkgConfig::EPOXY nlohmann_json::nlohmann_json)
set(HERITAGE_FAKE_OPENXR_JSON ${CMAKE_CURRENT_BINARY_DIR}/fake_openxr/heritage_fake_openxr.json)
file(GENERATE OUTPUT ${HERITAGE_FAKE_OPENXR_JSON} CONTENT
"{
  \"file_format_version\": \"1.0.0\",
  \"runtime\": {
    \"name\": \"Heritage fake OpenXR runtime\",
    \"library_path\": \"$<TARGET_FILE:heritage_fake_openxr>\"
  }
}
")
heritage_add_test_suite(heritage_app_xr_tests
  SOURCES xr_display_test.cpp x_session_driver.cpp ../support/no_leak_check.cpp
  LIBS heritage_app)
add_dependencies(heritage_app_xr_tests heritage_fake_openxr)
target_compile_definitions(heritage_app_xr_tests PRIVATE HERITAGE_FAKE_OPENXR_JSON="${HERITAGE_FAKE_OPENXR_JSON}")

# The practice trial and the stored NASA-TLX presentation in `heritage session
# run` (protocols/session-test-practice.json), driven by xdotool in a private Xvfb.
heritage_add_test_suite(heritage_app_practice_tests
  SOURCES session_practice_test.cpp x_session_driver.cpp ../support/no_leak_check.cpp
  LIBS heritage_app)

# One servo tick: a simulated trial and the live engine send identical forces.
heritage_add_test_suite(heritage_servo_equivalence_tests SOURCES servo_equivalence_test.cpp LIBS heritage_app)
