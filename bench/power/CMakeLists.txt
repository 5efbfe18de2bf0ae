# The power-sim fidelity knob (issue 19 item 6): each scene fidelity knob's
# cost per replicate against the change in the estimated power of the
# embroidery mode effect. Built with the power-sim library (study/power).
if(TARGET heritage_study_power)
  heritage_add_benchmark(power_fidelity_bench SOURCES fidelity_bench.cpp LIBS heritage_study_power nlohmann_json::nlohmann_json)
endif()
