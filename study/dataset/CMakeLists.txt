# heritage_study_dataset: a study database -> analysis::Dataset (the one edge
# from the study layer into analysis; analysis/ itself never sees the study).
add_library(heritage_study_dataset STATIC study_dataset.cpp study_analysis.cpp replication.cpp)
target_link_libraries(heritage_study_dataset PUBLIC heritage_study heritage_analysis)
