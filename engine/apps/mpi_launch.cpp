#include "engine/apps/mpi_launch.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/common/error.h"
#if BRISANCE_MPI
#include "engine/parallel/comm.h"
#include "engine/parallel/mpi_run.h"
#endif

namespace brisance {

bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

int run_as_rank(const std::function<int(RankSplit*)>& once) {
#if BRISANCE_MPI
  parallel::MpiSession session;
  parallel::Comm comm;
  if (comm.size() == 1) return once(nullptr);
  parallel::MpiRankSplit split(comm);
  int code = 3;
  std::string reason;
  try {
    return once(&split);
  } catch (const parallel::RankFailure& e) {
    reason = e.what();
  } catch (const InputError& e) {
    code = 2;
    reason = e.pointer() + ": " + e.what();
  } catch (const std::exception& e) {
    reason = e.what();
  }
  if (comm.rank() != 0) {
    comm.report_failure(reason);
    // Rank 0 ends the job; should it be unable to, this rank does after a grace period.
    for (int waited_s = 0; waited_s < 60; ++waited_s) ::sleep(1);
    comm.abort(code);
  }
  std::fprintf(stderr, "%s: %s\n", code == 2 ? "error" : "run failed", reason.c_str());
  comm.abort(code);
#else
  (void)once;
  throw InputError("mpirun", "this brisance was built without MPI (-DBRISANCE_MPI=OFF): mpirun "
                             "would start independent copies of the same run; rebuild with "
                             "Open MPI (libopenmpi-dev) found, or run without mpirun");
#endif
}

}  // namespace brisance
