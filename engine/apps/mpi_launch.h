#pragma once
// How a command runs as one rank of `mpirun -np R brisance COMMAND` (run, resume).
#include <functional>

#include "engine/api/rank_split.h"

namespace brisance {

/// True when mpirun (Open MPI, or another PMI launcher) started this process.
bool launched_by_mpirun();

/// Runs `once` as this process's rank: with a RankSplit over every rank, or with null when the
/// job has one rank. A failure that not every rank meets (a rank out of memory, a message that
/// failed) would leave the others waiting forever: the failing rank tells rank 0 (which is told
/// at its next wait), rank 0 prints the reason and ends every rank (exit 2 bad input, 3 failed).
/// Built without MPI it refuses (InputError): mpirun would start R copies of one run.
int run_as_rank(const std::function<int(RankSplit*)>& once);

}  // namespace brisance
