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

EnergyAccount EnergyAccount::from_json(const nlohmann::json& j) {
  EnergyAccount e;
  e.kinetic_translational_J = j.at("kinetic_translational_J").get<double>();
  e.kinetic_rotational_J = j.at("kinetic_rotational_J").get<double>();
  e.beam_elastic_J = j.at("beam_elastic_J").get<double>();
  e.contact_J = j.at("contact_J").get<double>();
  e.damping_dissipated_J = j.at("damping_dissipated_J").get<double>();
  e.contact_dissipated_J = j.at("contact_dissipated_J").get<double>();
  e.broken_beams_J = j.at("broken_beams_J").get<double>();
  e.external_work_J = j.at("external_work_J").get<double>();
  e.contact_onset_J = j.at("contact_onset_J").get<double>();
  e.balance_error = j.at("balance_error").get<double>();
  return e;
}

}  // namespace brisance
