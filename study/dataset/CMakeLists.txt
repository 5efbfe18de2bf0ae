# heritage_study_dataset: a study database -> analysis::Dataset (the one edge
# from the study layer into analysis; analysis/ itself never sees the study).
heritage_study_module(dataset SOURCES study_dataset.cpp study_analysis.cpp planned_analysis.cpp replication.cpp study_models.cpp
  PUBLIC heritage_analysis heritage_study_protocol
  PRIVATE heritage_study_store heritage_models nlohmann_json::nlohmann_json)
