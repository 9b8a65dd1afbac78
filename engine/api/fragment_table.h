#pragma once
// Every fragment of a run, one row each (DIR/fragments.csv): which replica, how many particles,
// its mass, where its centre of mass is and how fast it moves at the end of the run.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/analysis/fit_api.h"
#include "engine/model/particle_store.h"

namespace brisance {

class FragmentTable {
 public:
  /// Appends the fragments of one replica: `labels` over `particles` (final state), masses
  /// from `density_kg_m3` and the radii (so clamped particles weigh what they are made of).
  void add(int replica, const analysis::FragmentLabels& labels, const ParticleStore& particles,
           double density_kg_m3);

  std::size_t size() const { return size_.size(); }
  /// The CSV text: replica (0-based, as in history.csv), fragment (id within the replica, by lowest particle index),
  /// size_particles, mass_kg, equivalent_diameter_mm (of a sphere of the fragment's volume, the
  /// x of the MPF), centroid_{x,y,z}_mm, velocity_{x,y,z}_m_s, speed_m_s.
  std::string csv() const;

  /// For a checkpoint: exact doubles, read back by from_json.
  nlohmann::json to_json() const;
  static FragmentTable from_json(const nlohmann::json& j);

 private:
  std::vector<std::uint32_t> replica_, id_;
  std::vector<std::uint64_t> size_;
  std::vector<double> mass_kg_, volume_m3_, cx_, cy_, cz_, vx_, vy_, vz_;
};

}  // namespace brisance
