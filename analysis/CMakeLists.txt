# heritage_analysis: datasets (CSV, study database), exact-decimal input,
# ANOVA (one-way, two-way between, mixed), descriptives, power, summary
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
  mixed_anova.cpp
  descriptives.cpp
  power.cpp
  consistency.cpp
  report.cpp
  r_script.cpp
  svg_plot.cpp
  study_dataset.cpp
)
target_include_directories(heritage_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(heritage_analysis
  PUBLIC heritage_common Boost::headers nlohmann_json::nlohmann_json SQLite::SQLite3)
# The mixed models (issue 16): formula, model frame, LMM.
add_subdirectory(models)
