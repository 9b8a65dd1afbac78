#include "engine/kernel/energy.h"

namespace brisance {

nlohmann::json EnergyAccount::to_json() const {
  return {{"kinetic_translational_J", kinetic_translational_J},
          {"kinetic_rotational_J", kinetic_rotational_J},
          {"beam_elastic_J", beam_elastic_J},
          {"contact_J", contact_J},
          {"damping_dissipated_J", damping_dissipated_J},
          {"bond_damping_dissipated_J", bond_damping_dissipated_J},
          {"contact_dissipated_J", contact_dissipated_J},
          {"broken_beams_J", broken_beams_J},
          {"external_work_J", external_work_J},
          {"contact_onset_J", contact_onset_J},
          {"total_J", total_J()},
          {"balance_error", balance_error}};
}

}  // namespace brisance
