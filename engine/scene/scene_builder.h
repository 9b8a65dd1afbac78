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
#include "engine/scene/crack_cut.h"
#include "engine/scene/packing_import.h"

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
  /// Scenes read from scene.packing_file: where from ({"path", "format", "length_unit", ...});
  /// null when the scene was built in place (to_json writes "packing_file" only when set).
  nlohmann::json packing_file;
  nlohmann::json to_json() const;
};

/// A scene's geometry before a material gives it masses, weak beams and a beam section: what a
/// packing file stores (engine/io/packing_file.h). Particles at rest with the identity
/// orientation and no mass yet; every beam intact with stiffness factor 1.
struct SceneGeometry {
  ParticleStore particles;  ///< positions, radii, tags (free_surface), regions (crack flanks)
  BeamStore beams;
  double d_min_m = 0, d_max_m = 0;  ///< the diameters the beam width and the contact skin use
  std::size_t free_surface_particles = 0;  ///< how many the free-surface rule tagged
  CrackCutSummary crack;                   ///< crack cube: what the cut removed
  SceneSummary::StageTimes times;          ///< packing, beams, sort and the cut and tags (finish)
};

/// The geometry of `scene` (validated, lengths in mm): the packing the scene asks for, its beams
/// (bond rule), Morton order, crack cut and free-surface tags. Deterministic for a seed (random
/// packings use it; fcc and disk lattices do not). Throws InputError like build_scene.
SceneGeometry build_geometry(const nlohmann::json& scene, std::uint64_t seed, const StageMonitor& monitor = {});

/// The geometry of spheres read from another program's file, inside the shape `scene` describes:
/// beams by scene.bond_tolerance, then as build_geometry. d_min and d_max are the smallest and
/// largest diameters present. Throws InputError("/scene/packing_file", ...) naming the file and
/// line of a sphere whose centre lies outside the shape, and for a disk scene.
SceneGeometry geometry_from_spheres(const nlohmann::json& scene, const ImportedSpheres& spheres,
                                    const StageMonitor& monitor = {});

/// Gives a geometry its material: masses from the density, weak beams drawn with `seed`, the
/// beam section (w = beam_width_factor × d_min). build_scene = finish_scene(build_geometry).
Model finish_scene(SceneGeometry geometry, const nlohmann::json& scene, const Material& material,
                   std::uint64_t seed, SceneSummary* summary = nullptr);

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
