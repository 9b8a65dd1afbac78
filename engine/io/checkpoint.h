#pragma once
// Checkpoint files: the whole changing state of a run at a step boundary, so `brisance resume`
// continues to the same bits as a run that was never stopped.
//
// Layout (host byte order, recorded in the header):
//   header   16-byte magic "BRISANCE-CKPT\n\0\0", u32 format, u32 byte-order mark 0x01020304,
//            40-byte writer ("<version> git <commit>", zero-padded)
//   payload  the run's own state as CBOR (engine/api: job, replica, results so far), then every
//            particle array, every beam array (compaction included) and the SimulationState
//            (counters, energy accounts, contact lists, each load's state), each as
//            u64 count + raw values
//   trailer  u64 payload bytes, u32 CRC-32 (zlib) of the payload, "END\0"
// Written through AtomicFile (temporary file, fsync, rename, directory fsync), so a crash
// while writing leaves the previous checkpoint intact.
#include <cstdint>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/kernel/simulation.h"
#include "engine/model/model.h"

namespace brisance {

/// Bumped whenever the payload's layout or meaning changes; other formats are refused.
inline constexpr std::uint32_t kCheckpointFormat = 1;

struct CheckpointContents {
  nlohmann::json run;
  ParticleStore particles;
  BeamStore beams;
  SimulationState simulation;
};

void write_checkpoint(const std::filesystem::path& path, const nlohmann::json& run,
                      const Model& model, const SimulationState& simulation);

/// Reads and checks a checkpoint. Throws InputError(path, ...) saying what is wrong: missing,
/// not a checkpoint, another format version (naming the writer), another byte order, cut
/// short or damaged (checksum).
CheckpointContents read_checkpoint(const std::filesystem::path& path);

}  // namespace brisance
