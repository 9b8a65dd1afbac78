#pragma once
// The energy accounts of a run (DESIGN §3.5). The balance
//   kinetic + elastic + contact + dissipated + broken − external work − contact onset
// stays constant for a correct run; its drift relative to the energy scale is the error.
#include <nlohmann/json.hpp>

namespace brisance {

struct EnergyAccount {
  double kinetic_translational_J = 0;
  double kinetic_rotational_J = 0;
  double beam_elastic_J = 0;
  double contact_J = 0;
  double damping_dissipated_J = 0;   ///< mass-proportional damping
  double bond_damping_dissipated_J = 0;  ///< bond (relative-velocity) dashpots of intact beams
  double contact_dissipated_J = 0;   ///< contact dashpots and friction
  double broken_beams_J = 0;         ///< elastic energy held by beams when they broke
  double external_work_J = 0;
  double contact_onset_J = 0;        ///< contact energy of pairs that overlapped when their beam broke
  double balance_error = 0;          ///< |total − total₀| / energy scale

  double mechanical_J() const {
    return kinetic_translational_J + kinetic_rotational_J + beam_elastic_J + contact_J;
  }
  double total_J() const {
    return mechanical_J() + damping_dissipated_J + bond_damping_dissipated_J +
           contact_dissipated_J + broken_beams_J -
           external_work_J - contact_onset_J;
  }
  nlohmann::json to_json() const;
  /// The accounts of to_json() back (total_J is derived, not read).
  static EnergyAccount from_json(const nlohmann::json& j);
};

}  // namespace brisance
