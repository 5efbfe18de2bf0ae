# heritage_study_benchreport: the accuracy-against-time report's pure part
# (the knob catalogue, Google Benchmark JSON in, markdown and SVG out).
heritage_study_module(benchreport SOURCES report.cpp
  PRIVATE heritage_analysis nlohmann_json::nlohmann_json)
