heritage_add_test_suite(heritage_models_tests
  SOURCES
    formula_test.cpp
    lmm_reference_test.cpp
    lmm_r_crosscheck_test.cpp
    model_cli_test.cpp
  LIBS heritage_models)
