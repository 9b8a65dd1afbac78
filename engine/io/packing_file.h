#pragma once
// brisance's own packing file (`brisance pack JOB --out FILE`, read back through
// scene.packing_file): a scene's geometry as built, so many runs share one packing instead of
// each rebuilding it.
//
// Framed like a checkpoint (engine/io/framed_file.h: magic "BRISANCE-PACK\n", format, writer,
// CRC-32). Payload, SI units (m), host byte order:
//   CBOR record   {"units": {...}, "scene": the job's validated scene object, "seed",
//                  "particles", "beams", "d_min_m", "d_max_m", "free_surface_particles",
//                  "crack": {"beams_removed", "upper_flank", "lower_flank"}, "created_utc",
//                  "source": "built" or the packing file it was made from}
//   particles     px, py, pz, radius (m); tag (bits, engine/model/particle_store.h); region
//   beams         i, j (particle ids, i < j); rest_length (m); ax, ay, az (rest chord i → j)
// Masses, weak beams and the beam section are not stored: they come from the job reading the
// file (material and seed), so one packing serves runs of different materials.
#include <cstdint>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/model/beam_store.h"
#include "engine/model/particle_store.h"

namespace brisance {

/// Bumped whenever the payload's layout or meaning changes; other formats are refused.
inline constexpr std::uint32_t kPackingFormat = 1;

struct PackingContents {
  nlohmann::json record;    ///< the CBOR record above
  ParticleStore particles;  ///< positions, radii, tags, regions; at rest, no mass yet
  BeamStore beams;          ///< every beam intact, stiffness factor 1
};

/// Writes `path` atomically. `record` must hold the fields above except "units" and
/// "created_utc", which are added here. Throws InputError(path, ...) when it cannot be written
/// or when a beam is broken or weak (a geometry has neither).
void write_packing(const std::filesystem::path& path, nlohmann::json record,
                   const ParticleStore& particles, const BeamStore& beams);

/// Reads and checks a packing file: framing (magic, format, byte order, length, CRC-32) and
/// contents (array lengths, beam ends in range, counts as recorded). Throws InputError(path, ...)
/// saying what is wrong.
PackingContents read_packing(const std::filesystem::path& path);

/// True when the file starts like a brisance packing file (its magic), whatever else it holds.
bool looks_like_packing_file(const std::filesystem::path& path);

}  // namespace brisance
