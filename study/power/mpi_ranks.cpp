#include "study/power/mpi_ranks.hpp"

#include <chrono>
#include <cstdlib>
#include <thread>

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
namespace {
// Completes a nonblocking collective, sleeping between tests: a blocking one
// busy-polls, taking a core from the ranks still at work.
void wait_sleeping(MPI_Request& request) {
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}
}  // namespace

bool mpi_built() { return true; }

MpiWorld mpi_start() {
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
  if (!launched) return {};
  // The worker threads (--jobs) never call MPI; the main thread does.
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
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
  // Wait for every rank to finish before the gather, without spinning.
  MPI_Request barrier;
  MPI_Ibarrier(MPI_COMM_WORLD, &barrier);
  wait_sleeping(barrier);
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

std::string mpi_broadcast(const std::string& text) {
  if (!g_started) return text;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int length = static_cast<int>(text.size());
  MPI_Request request;
  MPI_Ibcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD, &request);
  wait_sleeping(request);
  std::string out = rank == 0 ? text : std::string(static_cast<size_t>(length), '\0');
  MPI_Ibcast(out.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD, &request);
  wait_sleeping(request);
  return out;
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
std::string mpi_broadcast(const std::string& text) { return text; }
int mpi_agree_exit_code(int rank0_code) { return rank0_code; }
void mpi_finish() { (void)g_started; }

#endif

}  // namespace heritage::study::power
