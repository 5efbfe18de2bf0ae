heritage_study_module(participants
  SOURCES population.cpp trial_runner.cpp response_model.cpp simulate.cpp
  PUBLIC heritage_study_logger heritage_study_session heritage_engine glm::glm Boost::headers nlohmann_json::nlohmann_json
  PRIVATE heritage_study_enrollment heritage_study_protocol heritage_study_questionnaire heritage_study_store Threads::Threads)
