# heritage_analysis: datasets (CSV; study databases reach it through
# study/dataset), exact-decimal input,
# ANOVA (one-way, and any between x within factorial design), descriptives, power, summary
# consistency checks and the report writers (DESIGN.md, issue 3).
add_library(heritage_analysis STATIC
  bulk_memory.cpp
  decimal.cpp
  csv.cpp
  dataset.cpp
  distributions.cpp
  linear_model.cpp
  oneway.cpp
  anova.cpp
  sphericity.cpp
  descriptives.cpp
  power.cpp
  consistency.cpp
  report.cpp
  r_script.cpp
  svg_plot.cpp
  measure_analysis.cpp
  rank_tests.cpp
)
target_include_directories(heritage_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_analysis
  PUBLIC heritage_common Boost::headers Eigen3::Eigen nlohmann_json::nlohmann_json)
# The mixed models (issue 16): formula, model frame, LMM.
add_subdirectory(models)
