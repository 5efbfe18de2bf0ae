if(TARGET heritage_study_power)
  heritage_add_benchmark(power_sim_bench SOURCES power_sim_bench.cpp LIBS heritage_study_power heritage_study)
endif()
