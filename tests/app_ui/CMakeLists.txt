file(GLOB heritage_app_ui_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
heritage_add_test_suite(heritage_app_ui_tests SOURCES ${heritage_app_ui_test_sources} LIBS heritage_app_ui)
