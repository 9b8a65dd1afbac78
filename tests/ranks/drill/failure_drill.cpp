// A failure on one rank only, as a rank out of memory would meet it: rank 1 reports and never
// joins the collective the others wait in. Rank 0 must learn the reason from inside its wait
// (not hang), print it and end every rank with exit code 3.
#include <unistd.h>

#include <cstdio>

#include "engine/parallel/comm.h"

int main() {
  using namespace brisance::parallel;
  MpiSession session;
  Comm comm;
  try {
    if (comm.rank() == 1) {
      comm.report_failure("planted failure in the drill");
      for (;;) ::sleep(1);  // rank 0 ends the job
    }
    comm.all(true);
    std::fprintf(stderr, "drill: rank %d saw no failure\n", comm.rank());
    return 1;
  } catch (const RankFailure& e) {
    std::fprintf(stderr, "run failed: %s\n", e.what());
    comm.abort(3);
  }
}
