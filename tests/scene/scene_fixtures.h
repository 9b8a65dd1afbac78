#pragma once
// Complete "scene" objects as the validated job holds them (every default present).
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "engine/model/model.h"

namespace brisance::test {

/// The "scene" object with every default of schemas/job.schema.json, as validate_job fills it,
/// so the tests follow the documented defaults (e.g. bond_tolerance).
inline nlohmann::json default_scene() {
  std::ifstream f(BRISANCE_SOURCE_DIR "/schemas/job.schema.json");
  if (!f) throw std::runtime_error("cannot read schemas/job.schema.json");
  const nlohmann::json schema = nlohmann::json::parse(f);
  nlohmann::json scene = nlohmann::json::object();
  for (const auto& [key, field] : schema.at("properties").at("scene").at("properties").items())
    scene[key] = field.at("default");
  return scene;
}

inline nlohmann::json box_scene(double edge_mm, double d_mm, const char* packing) {
  nlohmann::json s = default_scene();
  s["kind"] = "box";
  s["size_mm"] = {edge_mm, edge_mm, edge_mm};
  s["particle_diameter_mm"] = d_mm;
  s["packing"] = packing;
  return s;
}

inline nlohmann::json cylinder_scene(double diameter_mm, double length_mm, double hole_mm,
                                     double d_mm, const char* packing) {
  nlohmann::json s = box_scene(3.0, d_mm, packing);
  s["kind"] = "cylinder";
  s["diameter_mm"] = diameter_mm;
  s["length_mm"] = length_mm;
  s["hole_diameter_mm"] = hole_mm;
  return s;
}

/// Beams attached to each particle.
inline std::vector<int> beam_counts(const Model& m) {
  std::vector<int> c(m.particles.size(), 0);
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    ++c[m.beams.i[b]];
    ++c[m.beams.j[b]];
  }
  return c;
}

}  // namespace brisance::test
