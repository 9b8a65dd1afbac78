#pragma once
// RankSplit over MPI: what `mpirun -np R brisance run JOB` hands to run_job.
#include <memory>

#include "engine/api/rank_split.h"
#include "engine/parallel/comm.h"

namespace brisance::parallel {

class MpiRankSplit : public RankSplit {
 public:
  explicit MpiRankSplit(Comm& comm) : comm_(comm) {}
  int rank() const override { return comm_.rank(); }
  int ranks() const override { return comm_.size(); }
  std::unique_ptr<RankPart> split(Model& whole, std::vector<std::unique_ptr<Load>>& loads,
                                  double skin_m, double dt_s) override;
  bool any(bool local) override { return comm_.any(local); }

 private:
  Comm& comm_;
};

}  // namespace brisance::parallel
