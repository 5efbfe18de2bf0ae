heritage_add_test_suite(heritage_engine_scene_tests SOURCES scene_test.cpp effect_set_test.cpp scene_cli_test.cpp
  LIBS heritage_engine)
