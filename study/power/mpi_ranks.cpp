#include "study/power/mpi_ranks.hpp"

#include <cstdlib>

#ifdef HERITAGE_HAVE_MPI
// The C API only: Open MPI's deprecated C++ bindings need their own library.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace heritage::study::power {

namespace {
bool g_started = false;  // set once, by mpi_start on the main thread
}

#ifdef HERITAGE_HAVE_MPI

bool mpi_built() { return true; }

MpiWorld mpi_start() {
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
  if (!launched) return {};
  MPI_Init(nullptr, nullptr);
  g_started = true;
  MpiWorld w;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  return w;
}

std::vector<std::string> mpi_gather(const std::string& mine) {
  if (!g_started) return {mine};
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // Parts may exceed 2 GiB in total only for absurd runs; counts are int as MPI wants.
  int length = static_cast<int>(mine.size());
  std::vector<int> lengths(static_cast<size_t>(size));
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(static_cast<size_t>(size), 0);
  int total = 0;
  for (int r = 0; r < size; ++r) {
    offsets[static_cast<size_t>(r)] = total;
    total += lengths[static_cast<size_t>(r)];
  }
  std::string all(rank == 0 ? static_cast<size_t>(total) : 0, '\0');
  MPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> parts;
  if (rank == 0)
    for (int r = 0; r < size; ++r)
      parts.push_back(all.substr(static_cast<size_t>(offsets[static_cast<size_t>(r)]),
                                 static_cast<size_t>(lengths[static_cast<size_t>(r)])));
  return parts;
}

int mpi_agree_exit_code(int rank0_code) {
  if (!g_started) return rank0_code;
  int code = rank0_code;
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return code;
}

void mpi_finish() {
  if (g_started) MPI_Finalize();
  g_started = false;
}

#else

bool mpi_built() { return false; }
MpiWorld mpi_start() { return {}; }
std::vector<std::string> mpi_gather(const std::string& mine) { return {mine}; }
int mpi_agree_exit_code(int rank0_code) { return rank0_code; }
void mpi_finish() { (void)g_started; }

#endif

}  // namespace heritage::study::power
