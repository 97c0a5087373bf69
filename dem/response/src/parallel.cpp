#include "dem_response/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#ifdef GRANULAR_HAVE_MPI
#include <mpi.h>
#endif

namespace granular::dem {

#ifdef GRANULAR_HAVE_MPI
MpiJobSession::MpiJobSession() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    MPI_Init(nullptr, nullptr);
    owner_ = true;
  }
}
MpiJobSession::~MpiJobSession() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (owner_ && !finalised) MPI_Finalize();
}
namespace {
bool mpi_on() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  return initialised && !finalised;
}
}  // namespace
int mpi_rank() {
  int r = 0;
  if (mpi_on()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int mpi_size() {
  int s = 1;
  if (mpi_on()) MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}
void mpi_barrier() {
  if (mpi_on()) MPI_Barrier(MPI_COMM_WORLD);
}
bool mpi_any(bool flag) {
  if (!mpi_on()) return flag;
  int local = flag ? 1 : 0, global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return global != 0;
}
#else
MpiJobSession::MpiJobSession() = default;
MpiJobSession::~MpiJobSession() = default;
int mpi_rank() { return 0; }
int mpi_size() { return 1; }
void mpi_barrier() {}
bool mpi_any(bool flag) { return flag; }
#endif

void run_jobs(int count, int threads, const std::function<void(int)>& job) {
  const int rank = mpi_rank(), size = mpi_size();
  std::vector<int> mine;
  for (int k = rank; k < count; k += size) mine.push_back(k);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto worker = [&] {
    for (;;) {
      const std::size_t k = next++;
      if (k >= mine.size() || failed) return;
      try {
        job(mine[k]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  const int n = std::max(1, std::min<int>(threads, int(mine.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace granular::dem
