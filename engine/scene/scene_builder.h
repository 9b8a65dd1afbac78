#pragma once
// Job "scene" → Model: packing, beams, weak-beam disorder, tags, Morton order, beam section.
//
// Coordinates (SI): a box spans [0, size] on each axis; a cylinder has its axis on z through
// x = y = 0 and spans z in [0, length]. Particles lie wholly inside the shape.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/common/stage_monitor.h"
#include "engine/model/model.h"

namespace brisance {

struct SceneSummary {
  std::size_t particles = 0, beams = 0, weak_beams = 0;
  std::size_t free_surface_particles = 0;  ///< tagged tag::free_surface
  /// Solid fraction away from the boundary (deeper than 2 largest diameters, sampled).
  double packing_fraction = 0;
  double packing_fraction_global = 0;  ///< particle volume / shape volume
  double beams_per_particle = 0;  ///< mean beams per particle (coordination), 2·beams/particles
  double d_min_m = 0, d_max_m = 0, volume_m3 = 0;
  std::string packing;  ///< "fcc" | "random"
  /// Crack cube only: what the crack cut did (to_json writes "crack" only when has_crack).
  bool has_crack = false;
  std::size_t crack_beams_removed = 0;
  std::size_t crack_upper_flank_particles = 0, crack_lower_flank_particles = 0;
  double crack_area_m2 = 0;
  /// Wall seconds of the build's stages: packing (deposition, FCC or disk), beams (neighbour
  /// search and bonds), sort (Morton order of particles and beams), finish (crack cut, weak
  /// beams, surface tags, packing-fraction sample). Not part of to_json (results report them
  /// under "timing").
  struct StageTimes {
    double packing_s = 0, beams_s = 0, sort_s = 0, finish_s = 0;
    double total_s() const { return packing_s + beams_s + sort_s + finish_s; }
  } times;
  nlohmann::json to_json() const;
};

/// `scene` is the validated job "scene" object (all defaults present, lengths in mm); it is
/// converted to SI here. Sets model.section (w = beam_width_factor × d_min, E, G = E/(2(1+ν)))
/// and model.material. Deterministic for a seed. Throws InputError naming the field (e.g.
/// "/scene/hole_diameter_mm") and the allowed range for bad or unbuildable input. `monitor`
/// hears the stages ("packing", "beams", "sort", "finish") and may cancel the build (Cancelled).
Model build_scene(const nlohmann::json& scene, const Material& material, std::uint64_t seed,
                  SceneSummary* summary = nullptr, const StageMonitor& monitor = {});

/// Cheap estimate before allocation (no packing done): particle and beam counts for the memory
/// guard, from the bulk packing fraction and coordination of each packing. Throws InputError
/// like build_scene for bad input.
struct SceneEstimate {
  std::uint64_t particles, beams;
};
SceneEstimate estimate_scene(const nlohmann::json& scene);

}  // namespace brisance
