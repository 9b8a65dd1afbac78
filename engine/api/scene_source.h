#pragma once
// Where a job's particles come from: packed in place by the scene builder, or read from
// scene.packing_file (a brisance packing file, or spheres from a CSV, LAMMPS or Yade file).
#include <cstdint>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/model/model.h"
#include "engine/scene/scene_builder.h"

namespace brisance {

/// The geometry of the validated job's scene for `seed`, and, for a packing file, what the
/// result's scene.packing_file says about it ({"path", "format", "length_unit", "spheres",
/// "made_with_seed"}; null when built in place). Throws InputError naming the field (a brisance
/// packing file built for another scene: the first scene field that differs) or the file and
/// line of a malformed text packing.
struct JobGeometry {
  SceneGeometry geometry;
  nlohmann::json source;
};
JobGeometry job_geometry(const nlohmann::json& job, std::uint64_t seed, const StageMonitor& monitor = {});

/// job_geometry + finish_scene: the model a run of `job` starts from (replica seed `seed`).
Model build_job_scene(const nlohmann::json& job, const Material& material, std::uint64_t seed,
                      SceneSummary* summary = nullptr, const StageMonitor& monitor = {});

/// Particle and beam counts before anything is built, for the memory guard: estimate_scene for
/// a scene built in place, the recorded counts of a brisance packing file, and for a text packing
/// the number of data lines with the coordination the bond tolerance gives a random packing.
SceneEstimate estimate_job_scene(const nlohmann::json& job);

/// `brisance pack`: builds the job's geometry (with job.seed) and writes it to `path` as a
/// brisance packing file. Returns the file's record (counts, d_min, d_max, ...).
nlohmann::json write_job_packing(const nlohmann::json& job, const std::filesystem::path& path);

}  // namespace brisance
