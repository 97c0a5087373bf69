// Independent jobs spread over MPI ranks (static: job % size == rank) and
// threads within a rank (dynamic).  MPI is optional at compile time
// (GRANULAR_HAVE_MPI); without it there is one rank.  Own code, not TBB:
// jobs are whole realizations (seconds each), which a shared counter over
// std::thread balances as well as a work-stealing scheduler would.
#pragma once

#include <functional>

namespace granular::dem {

// RAII: plain MPI_Init / MPI_Finalize (if nobody initialised MPI before) for
// the jobs of run_jobs, when built with MPI; a no-op otherwise.  Unlike
// fem_fe's MpiSession it initialises no deal.II third-party library, so the
// DEM needs no deal.II.  Create it only around work that uses the ranks:
// MPI start-up costs about a second.
class MpiJobSession {
public:
  MpiJobSession();
  ~MpiJobSession();
  MpiJobSession(const MpiJobSession&) = delete;
  MpiJobSession& operator=(const MpiJobSession&) = delete;

private:
  bool owner_ = false;
};

int mpi_rank();
int mpi_size();
void mpi_barrier();
// Logical OR of a flag over ranks (an error on one rank stops them all).
bool mpi_any(bool flag);

// Runs job(k) for the k in [0, count) that belong to this rank, on `threads`
// threads.  The first exception of a job is rethrown after all threads stop
// taking new jobs.
void run_jobs(int count, int threads, const std::function<void(int)>& job);

}  // namespace granular::dem
