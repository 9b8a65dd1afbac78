// The kernel-level tests of a run split over MPI ranks: every rank runs every test (in the same
// order, so their collective calls meet), and the process exit code is the same on every rank.
#include <gtest/gtest.h>
#include <mpi.h>

#include "engine/parallel/comm.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  brisance::parallel::MpiSession session;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) {
    // One report is enough to read; the other ranks' failures still fail the run below.
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = RUN_ALL_TESTS() != 0 ? 1 : 0, any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (failed) std::fprintf(stderr, "rank %d: tests failed\n", rank);
  return any;
}
