# heritage_study_power: simulation-based power (issue 19). MPI (Open MPI) is
# optional: HERITAGE_WITH_MPI defaults to ON when CMake finds it, and only
# mpi_ranks.cpp sees it.
find_package(MPI QUIET COMPONENTS C)
option(HERITAGE_WITH_MPI "Build power-sim with MPI (Open MPI) for mpirun runs" ${MPI_C_FOUND})
heritage_study_module(power
  SOURCES power_sim.cpp power_result.cpp planned_effects.cpp normal_model.cpp vary.cpp mpi_ranks.cpp
  PUBLIC heritage_study_dataset nlohmann_json::nlohmann_json
  PRIVATE heritage_study_participants heritage_study_protocol heritage_study_store heritage_study_enrollment
          heritage_analysis Boost::headers Threads::Threads)
if(HERITAGE_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(heritage_study_power PRIVATE MPI::MPI_C)
  target_compile_definitions(heritage_study_power PRIVATE HERITAGE_HAVE_MPI=1)
endif()
