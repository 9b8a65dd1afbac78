#pragma once
// Runs a validated job replica by replica with what a run emits while it runs: progress (and
// progress.json), the history (result and history.csv), VTK snapshots at their exact steps,
// and checkpoints (run.checkpoint_every_us / _wall_s, and on RunControl::interrupt); and
// continues a run from its checkpoint to the bits it would have reached without the stop.
#include <optional>

#include <nlohmann/json.hpp>

#include "engine/api/run_job.h"
#include "engine/io/checkpoint.h"

namespace brisance {

/// `job` validated and memory-checked. `resume`: a checkpoint of this job to continue from (its
/// run record names the replica and holds everything finished before it).
nlohmann::json run_validated_job(const nlohmann::json& job, const RunControl& control,
                                 std::optional<CheckpointContents> resume = std::nullopt);

}  // namespace brisance
