heritage_add_test_suite(heritage_engine_physics_tests
  SOURCES vase_surface_test.cpp rigid_contact_test.cpp puncture_test.cpp fabric_test.cpp
  LIBS heritage_engine)
