heritage_study_module(logger SOURCES telemetry.cpp logger.cpp
  PUBLIC heritage_study_store heritage_engine glm::glm Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
