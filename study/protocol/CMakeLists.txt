heritage_study_module(protocol SOURCES loader.cpp analysis_plan.cpp scene_overrides.cpp
  PUBLIC heritage_study_questionnaire heritage_engine nlohmann_json::nlohmann_json)
