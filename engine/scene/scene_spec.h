#pragma once
// The job's "scene" object, checked and converted to SI once, so packings never see mm.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "engine/scene/crack_cut.h"
#include "engine/scene/domain.h"

namespace brisance {

enum class PackingKind { fcc, random };

struct SceneSpec {
  Domain domain;
  double diameter_m = 1e-4;   ///< particle_diameter_mm
  double diameter_2_m = 0.0;  ///< particle_diameter_2_mm; 0 = monodisperse
  double fraction_2 = 0.5;    ///< number fraction of the second diameter
  PackingKind packing = PackingKind::fcc;
  double bond_tolerance = 0.25;
  double beam_width_factor = 0.6;
  std::optional<CrackGeometry> crack;  ///< kind "crack_cube": the box's pre-cut edge crack

  bool bidisperse() const { return diameter_2_m > 0 && diameter_2_m != diameter_m; }
  double d_min_m() const;
  double d_max_m() const;
  /// Number-weighted mean particle volume, m³.
  double mean_particle_volume_m3() const;
  const char* packing_name() const { return packing == PackingKind::fcc ? "fcc" : "random"; }
};

/// Reads a validated "scene" object (all defaults present, lengths in mm). Throws InputError
/// naming the field (JSON pointer "/scene/...") and the allowed range for a missing, mistyped or
/// out-of-range value, or a combination that cannot be built.
SceneSpec parse_scene(const nlohmann::json& scene);

}  // namespace brisance
