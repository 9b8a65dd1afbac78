#pragma once
// Job "load" and "scene.quiet_mantle" → Load objects on a Simulation (DESIGN §3.6). The job's
// units (mm, µs, MPa) become SI here, at the edge; the Load classes see SI only.
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/kernel/simulation.h"
#include "engine/model/model.h"

namespace brisance {

/// Adds the loads of a validated, default-filled job (validate_job) to `sim`, whose model is
/// `model` (the particles must not be renumbered afterwards). Load kinds that set initial
/// conditions instead of forces ("expansion") and "none" add nothing. Throws InputError with
/// the job's field pointer (e.g. "/load/stemming_mm") when a load refuses its settings.
void add_job_loads(const nlohmann::json& job, Model& model, Simulation& sim);
/// The same loads, in the order they must be applied, for a caller that hands them on (a run
/// split over ranks renumbers them first).
std::vector<std::unique_ptr<Load>> job_loads(const nlohmann::json& job, Model& model);

}  // namespace brisance
