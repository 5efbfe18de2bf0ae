heritage_study_module(enrollment SOURCES allocation.cpp enrollment.cpp
  PUBLIC heritage_study_store heritage_study_protocol
  PRIVATE nlohmann_json::nlohmann_json)
