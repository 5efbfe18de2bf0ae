// The MPI side of `heritage power-sim` (Open MPI), in one place. A build
// without MPI (HERITAGE_WITH_MPI=OFF), or a process not started by mpirun,
// is rank 0 of 1 and every call here is a no-op.
#pragma once

#include <string>
#include <vector>

namespace heritage::study::power {

struct MpiWorld {
  int rank = 0;
  int size = 1;
};

// Whether this build can run under mpirun.
bool mpi_built();

// MPI_Init when the process was started by mpirun (Open MPI's or a PMI
// launcher's environment), else {0, 1} without touching MPI.
MpiWorld mpi_start();

// Every rank calls it with its part; rank 0 gets every rank's part in rank
// order, the others an empty list. A rank that gets here first waits without
// spinning (it sleeps between polls), so that it leaves the core to the
// ranks still computing on an oversubscribed machine; so does a broadcast.
std::vector<std::string> mpi_gather(const std::string& mine);

// Every rank calls it; each gets rank 0's `text` (the others' argument is
// ignored).
std::string mpi_broadcast(const std::string& text);

// Rank 0's exit code, on every rank.
int mpi_agree_exit_code(int rank0_code);

// MPI_Finalize, if mpi_start initialised MPI.
void mpi_finish();

}  // namespace heritage::study::power
