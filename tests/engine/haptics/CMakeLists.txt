# The haptic device layer's tests. Everything runs in simulated time except
# the fake-libHD run (the fake's 1 kHz scheduler thread) and one short
# real-time ServoLoop run that asserts only gross properties.
add_library(heritage_fake_hd SHARED fake_hd/fake_hd.cpp)
target_include_directories(heritage_fake_hd PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_fake_hd PRIVATE heritage_warnings Threads::Threads)
set_target_properties(heritage_fake_hd PROPERTIES OUTPUT_NAME HD
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fake_hd)
add_library(heritage_incomplete_hd SHARED fake_hd/incomplete_hd.cpp)
target_include_directories(heritage_incomplete_hd PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_incomplete_hd PRIVATE heritage_warnings)
set_target_properties(heritage_incomplete_hd PROPERTIES OUTPUT_NAME HD
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/incomplete_hd)

heritage_add_test_suite(heritage_haptics_tests
  SOURCES
    device_limits_test.cpp
    simulated_touch_test.cpp
    quantize_test.cpp
    mouse_mapping_test.cpp
    touch_substeps_test.cpp
    safety_test.cpp
    passivity_test.cpp
    zwidth_test.cpp
    property_test.cpp
    servo_loop_test.cpp
    openhaptics_test.cpp
    usb_probe_test.cpp
    cli_test.cpp
  LIBS heritage_engine Threads::Threads)
add_dependencies(heritage_haptics_tests heritage_fake_hd heritage_incomplete_hd)
target_compile_definitions(heritage_haptics_tests PRIVATE
  HERITAGE_FAKE_LIBHD="$<TARGET_FILE:heritage_fake_hd>"
  HERITAGE_INCOMPLETE_LIBHD="$<TARGET_FILE:heritage_incomplete_hd>")
