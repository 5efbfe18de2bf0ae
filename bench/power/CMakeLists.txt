# Power by simulation (issue 19): power_sim_bench, replicate throughput; and
# power_fidelity_bench, the power-sim fidelity knob (item 6): each scene
# fidelity knob's cost per replicate against the change in the estimated
# power of the embroidery mode effect.
if(TARGET heritage_study_power)
  heritage_add_benchmark(power_sim_bench SOURCES power_sim_bench.cpp LIBS heritage_study_power heritage_study)
  heritage_add_benchmark(power_fidelity_bench SOURCES fidelity_bench.cpp LIBS heritage_study_power nlohmann_json::nlohmann_json)
endif()
