#include "engine/api/load_factory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "engine/api/crack_faces.h"
#include "engine/common/error.h"
#include "engine/loads/borehole_pressure.h"
#include "engine/loads/grinding.h"
#include "engine/loads/inflation.h"
#include "engine/loads/planar_constraint.h"
#include "engine/loads/quiet_boundary.h"
#include "engine/loads/trivino_mohanty.h"
#include "engine/scene/scene_spec.h"

namespace brisance {

namespace {

using json = nlohmann::json;
constexpr double kMm = 1e-3, kUs = 1e-6, kMPa = 1e6;

/// The Load classes name their SI settings ("/load/stemming_m"); users wrote the job's fields.
const std::map<std::string, std::string>& job_pointer_of() {
  static const std::map<std::string, std::string> m = {
      {"/load/hole_radius_m", "/scene/hole_diameter_mm"},
      {"/load/stemming_m", "/load/stemming_mm"},
      {"/load/vod_m_s", "/load/vod_m_s"},
      {"/load/pulse_duration_s", "/load/pulse_duration_us"},
      {"/load/post_fraction", "/load/post_fraction"},
      {"/load/post_duration_s", "/load/post_duration_us"},
      {"/load/P_peak_Pa", "/load/P_peak_MPa"},
      {"/load/rate_m_per_s3", "/load/inflation_rate_N_per_kg_s"},
      {"/load/axial_rate_m_per_s3", "/load/axial_rate_N_per_kg_s"},
      {"/load/tangential_rate_m_per_s3", "/load/tangential_rate_N_per_kg_s"},
      {"/load/P_app_Pa", "/load/P_app_MPa"},
      {"/load/duration_s", "/load/duration_us"},
      {"/load/fc_duration_s", "/load/returning_compressive"},
      {"/load/rc_duration_s", "/load/returning_tensile"},
      {"/load/crack", "/scene/crack"},
  };
  return m;
}

template <class Make>
auto with_job_pointers(Make make) {
  try {
    return make();
  } catch (const InputError& e) {
    const auto& m = job_pointer_of();
    const auto it = m.find(e.pointer());
    std::string pointer = it != m.end() ? it->second : e.pointer();
    if (e.pointer().rfind("/load/quiet", 0) == 0) pointer = "/scene/quiet_mantle";
    if (pointer == e.pointer()) throw;
    throw InputError(pointer, std::string(e.what()) + " (SI setting " + e.pointer().substr(1) +
                                  ", from the job field " + pointer.substr(1) + ")");
  }
}

double total_mass_kg(const ParticleStore& p) {
  double m = 0;
  for (std::size_t i = 0; i < p.size(); ++i) m += p.mass(i);
  return m;
}

/// Thickness of a one-layer slab: from the lowest sphere bottom to the highest sphere top.
double z_extent_m(const ParticleStore& p) {
  double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = std::min(lo, p.pz[i] - p.radius[i]);
    hi = std::max(hi, p.pz[i] + p.radius[i]);
  }
  return hi > lo ? hi - lo : 0.0;
}

std::unique_ptr<Load> borehole(const json& load, const json& scene, const Model& model) {
  BoreholeSettings s;
  s.hole_radius_m = 0.5 * scene["hole_diameter_mm"].get<double>() * kMm;
  if (scene["kind"] == "disk") {
    // A disk is one cross-section of the charge, not a charge column: the front would cross its
    // one-particle thickness in d/VOD (0.14 µs for 1 mm at 7300 m/s), several times shorter than
    // the ~1 µs rise of p(t), and a delay across one layer has nothing to act on; so the whole
    // wall is loaded at once, as on Paper I's FEM disks, with no stemming. The faces are the
    // particles' z extent (z_rear/z_front left NaN), so the wall area is 2πR × thickness.
    s.stemming_m = 0;
    s.vod_m_s = std::numeric_limits<double>::max();
  } else {
    // The scene spans z in [0, length]; the charge starts at the rear face z = 0.
    s.z_rear_m = 0;
    s.z_front_m = scene["length_mm"].get<double>() * kMm;
    s.stemming_m = load["stemming_mm"].get<double>() * kMm;
    s.vod_m_s = load["vod_m_s"].get<double>();
  }
  s.pulse_duration_s = load["pulse_duration_us"].get<double>() * kUs;
  s.post_fraction = load["post_fraction"].get<double>();
  s.post_duration_s = load["post_duration_us"].get<double>() * kUs;
  const std::string scope = load["post_scope"].get<std::string>();
  s.post_scope = scope == "borehole_wall"  ? PostPeakScope::borehole_wall
                 : scope == "bonded_only"  ? PostPeakScope::bonded_only
                 : scope == "crack_faces"  ? PostPeakScope::crack_faces
                                           : PostPeakScope::all_particles;
  const double P_peak_Pa = load["P_peak_MPa"].get<double>() * kMPa;
  BoreholePressure::PressureFn history;
  if (load["history"] == "pulse") {
    history = RectangularPulse(P_peak_Pa, s.pulse_duration_s);
  } else {
    TrivinoMohantyParameters tm;
    tm.P_peak_Pa = P_peak_Pa;
    history = TrivinoMohanty(tm);
  }
  return std::make_unique<BoreholePressure>(model.particles, s, std::move(history), P_peak_Pa,
                                            &model.beams, model.material.strain_threshold);
}

std::unique_ptr<Load> crack_pressure(const json& load, const json& scene, const Model& model) {
  if (scene["kind"] != "crack_cube")
    throw InputError("/load/kind", "load.kind = \"crack_pressure\" loads the flanks of a pre-cut "
                                   "crack and needs scene.kind = \"crack_cube\"; got scene.kind = " +
                                       scene["kind"].dump());
  const SceneSpec spec = parse_scene(scene);
  CrackPressureSettings s;
  s.P_app_Pa = load["P_app_MPa"].get<double>() * kMPa;
  s.duration_s = load["duration_us"].get<double>() * kUs;
  s.p0 = load["p0"].get<double>();
  s.returning_compressive = load["returning_compressive"].get<bool>();
  s.returning_tensile = load["returning_tensile"].get<bool>();
  // Half a diameter picks the outermost layer of a face, also on a random packing's rough one.
  return std::make_unique<CrackPressure>(
      s, crack_cube_faces(model.particles, *spec.crack, 0.5 * spec.d_max_m()), &model.beams);
}

std::unique_ptr<Load> quiet_mantle(const json& scene, const Model& model) {
  const double R = 0.5 * scene["diameter_mm"].get<double>() * kMm;
  const double Rh = 0.5 * scene["hole_diameter_mm"].get<double>() * kMm;
  const bool disk = scene["kind"] == "disk";
  const double L = disk ? z_extent_m(model.particles) : scene["length_mm"].get<double>() * kMm;
  QuietMantleSettings s;
  s.outer_radius_m = R;
  s.length_m = L;
  // Impedance of the assembly as built: its mass over the specimen's volume, and the
  // lattice's own long-wave speed (not the solid's), so the dashpots match what the wave sees.
  s.impedance.bulk_density_kg_m3 = total_mass_kg(model.particles) / (M_PI * (R * R - Rh * Rh) * L);
  s.impedance.p_wave_speed_m_s =
      disk ? in_plane_p_wave_speed_m_s(model) : lattice_p_wave_speed_m_s(model);
  return std::make_unique<QuietBoundary>(QuietBoundary::mantle(model.particles, s));
}

}  // namespace

void add_job_loads(const json& job, Model& model, Simulation& sim) {
  for (auto& l : job_loads(job, model)) sim.add_load(std::move(l));
}

std::vector<std::unique_ptr<Load>> job_loads(const json& job, Model& model) {
  std::vector<std::unique_ptr<Load>> out;
  const json& load = job["load"];
  const json& scene = job["scene"];
  const std::string kind = load["kind"].get<std::string>();
  if (kind == "borehole") {
    out.push_back(with_job_pointers([&] { return borehole(load, scene, model); }));
  } else if (kind == "inflation") {
    InflationSettings s;  // axis on z through x = y = 0, as the scene builds cylinders
    s.rate_m_per_s3 = load["inflation_rate_N_per_kg_s"].get<double>();
    out.push_back(with_job_pointers(
        [&]() -> std::unique_ptr<Load> { return std::make_unique<Inflation>(model.particles, s); }));
  } else if (kind == "grinding") {
    GrindingSettings s;
    s.axial_rate_m_per_s3 = load["axial_rate_N_per_kg_s"].get<double>();
    s.tangential_rate_m_per_s3 = load["tangential_rate_N_per_kg_s"].get<double>();
    s.torsion = load["torsion"] == "uniform" ? GrindingTorsion::uniform
                                             : GrindingTorsion::opposite_halves;
    out.push_back(with_job_pointers(
        [&]() -> std::unique_ptr<Load> { return std::make_unique<Grinding>(model.particles, s); }));
  } else if (kind == "crack_pressure") {
    out.push_back(with_job_pointers([&] { return crack_pressure(load, scene, model); }));
  }
  if (scene["quiet_mantle"].get<bool>())
    out.push_back(with_job_pointers([&] { return quiet_mantle(scene, model); }));
  // Last: it removes the out-of-plane part of everything added before it.
  if (scene["kind"] == "disk") out.push_back(std::make_unique<PlanarConstraint>());
  return out;
}

}  // namespace brisance
