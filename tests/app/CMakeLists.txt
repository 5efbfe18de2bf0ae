# The session app: its lock-free pieces and mouse mapping (unit tests) and
# `heritage session run` driven end to end with xdotool in a private Xvfb.
heritage_add_test_suite(heritage_app_tests
  SOURCES triple_buffer_test.cpp mouse_control_test.cpp live_engine_test.cpp
          x_session_driver.cpp session_e2e_test.cpp ../support/no_leak_check.cpp
          device_loss_test.cpp session_console_test.cpp
  LIBS heritage_app)
# The fake OpenHaptics runtime of the haptics tests: the multimodal arm's real
# OpenHapticsDevice path in a session.
if(TARGET heritage_fake_hd)
  add_dependencies(heritage_app_tests heritage_fake_hd)
  target_compile_definitions(heritage_app_tests PRIVATE HERITAGE_FAKE_LIBHD="$<TARGET_FILE:heritage_fake_hd>")
endif()
