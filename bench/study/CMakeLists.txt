heritage_add_benchmark(study_bench SOURCES trial_commit_bench.cpp telemetry_bench.cpp LIBS heritage_study)
if(TARGET heritage_study_dataset)
  heritage_add_benchmark(analyze_bench SOURCES analyze_bench.cpp LIBS heritage_study_dataset heritage_study_participants)
endif()
