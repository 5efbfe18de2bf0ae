# heritage_models: model formulas in lme4's syntax, R-style design matrices
# and the mixed models fitted on them (issue 16).
add_library(heritage_models STATIC
  formula.cpp
  model_frame.cpp
  lmm.cpp
  contrasts.cpp
  satterthwaite.cpp
  kenward_roger.cpp
  lmm_tests.cpp
  lmm_report.cpp
  factorial_lm.cpp
  studentized_range.cpp
  art.cpp
  art_report.cpp
  ordinal.cpp
  ordinal_frame.cpp
  ordinal_report.cpp
  ordinal_lr.cpp
  glmm.cpp
  glmm_frame.cpp
  glmm_report.cpp
)
target_include_directories(heritage_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_models
  PUBLIC heritage_analysis Eigen3::Eigen
  PRIVATE PkgConfig::NLOPT heritage_warnings)
