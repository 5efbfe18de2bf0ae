heritage_add_test_suite(heritage_models_tests
  SOURCES
    formula_test.cpp
    lmm_reference_test.cpp
    lmm_r_crosscheck_test.cpp
    model_cli_test.cpp
  LIBS heritage_models)
# Ordinal models and the aligned rank transform (helper ordart).
heritage_add_test_suite(heritage_models_ordinal_art_tests
  SOURCES
    art_test.cpp
    ordinal_test.cpp
    ordinal_art_r_crosscheck_test.cpp
    ordinal_lr_test.cpp
  LIBS heritage_models)
# Binomial and Poisson GLMMs (helper glmm).
heritage_add_test_suite(heritage_models_glmm_tests SOURCES glmm_test.cpp LIBS heritage_models)
