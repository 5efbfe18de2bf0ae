# heritage power-sim (issue 19): determinism over --jobs, MPI ranks and
# shards, checkpoint/resume after SIGKILL, bad input, and the validation mode
# against the noncentral F. The MPI tests need mpirun and an MPI build.
heritage_add_test_suite(heritage_power_tests SOURCES power_sim_test.cpp LIBS heritage_study_power heritage_analysis)
find_program(HERITAGE_MPIRUN mpirun)
if(HERITAGE_WITH_MPI AND HERITAGE_MPIRUN)
  target_compile_definitions(heritage_power_tests PRIVATE HERITAGE_TEST_MPIRUN="${HERITAGE_MPIRUN}")
endif()
