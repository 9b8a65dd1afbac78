#include "engine/scene/scene_builder.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "engine/common/error.h"
#include "engine/scene/bonds.h"
#include "engine/scene/crack_cut.h"
#include "engine/scene/deposition_packing.h"
#include "engine/scene/disk_packing.h"
#include "engine/scene/fcc_packing.h"
#include "engine/scene/morton.h"
#include "engine/scene/packing_measure.h"
#include "engine/scene/scene_spec.h"
#include "engine/scene/surface_tags.h"

namespace brisance {

namespace {

// Bulk figures of the packings for the estimate. FCC: exact. Random deposition: measured in the
// bulk of 3 mm cubes of 0.1 mm particles (mono; bidisperse 2:3 is within 3 %), coordination vs.
// bond tolerance interpolated linearly. At tolerance 0 the beams are the contacts: 6 per
// particle, as every sphere rests on three.
constexpr double kFccFraction = 0.74048;  // π/(3√2)
constexpr double kRandomFraction = 0.58;
struct CoordinationPoint {
  double tolerance, beams_per_particle;
};
constexpr CoordinationPoint kRandomCoordination[] = {
    {0.0, 6.0},  {0.05, 6.7}, {0.1, 7.35}, {0.15, 8.05}, {0.2, 8.77}, {0.25, 9.54},
    {0.3, 10.4}, {0.4, 12.2}, {0.5, 14.3}, {0.75, 22.3}, {1.0, 37.0}};
// A particle within one diameter of the surface holds about this share of a bulk particle's beams.
constexpr double kSurfaceBeamShare = 0.7;

double fcc_coordination(double tol) {
  // Shells at d, √2 d, √3 d; a beam needs distance < d(1 + tol).
  if (tol < std::sqrt(2.0) - 1.0) return 12;
  if (tol < std::sqrt(3.0) - 1.0) return 18;
  return 42;
}

double random_coordination(double tol) {
  const auto& t = kRandomCoordination;
  const std::size_t n = std::size(t);
  for (std::size_t k = 1; k < n; ++k) {
    if (tol <= t[k].tolerance) {
      const double f = (tol - t[k - 1].tolerance) / (t[k].tolerance - t[k - 1].tolerance);
      return t[k - 1].beams_per_particle +
             f * (t[k].beams_per_particle - t[k - 1].beams_per_particle);
    }
  }
  return t[n - 1].beams_per_particle;
}

/// FCC in a box counts exactly: sites sit on half-cell layers from r to L − r on each axis, half
/// of the layer grid's points are sites, and each of the six nearest-neighbour directions pairs
/// the sites of all but one layer on two of the axes.
SceneEstimate fcc_box_estimate(const SceneSpec& s) {
  const double half = 0.5 * s.diameter_m * std::sqrt(2.0);
  const auto layers = [&](double edge) {
    return std::floor((edge - s.diameter_m) / half * (1 + 1e-12)) + 1;
  };
  const double nx = layers(s.domain.size_m.x), ny = layers(s.domain.size_m.y),
               nz = layers(s.domain.size_m.z);
  const double sites = std::ceil(0.5 * nx * ny * nz);
  double pairs = (nx - 1) * (ny - 1) * nz + (nx - 1) * ny * (nz - 1) + nx * (ny - 1) * (nz - 1);
  pairs *= fcc_coordination(s.bond_tolerance) / 12.0;  // farther shells: scale (rough)
  return {static_cast<std::uint64_t>(sites), static_cast<std::uint64_t>(std::max(0.0, pairs))};
}

SceneEstimate estimate(const SceneSpec& s) {
  if (s.domain.kind == ShapeKind::disk) {
    const DiskEstimate d = estimate_disk(s.domain, s.diameter_m);
    return {d.particles, d.beams};
  }
  const bool fcc = s.packing == PackingKind::fcc;
  // Absurd scenes must still give a representable (huge) count, so the guards can refuse them.
  const auto count = [](double v) {
    return v >= 1e18 ? std::uint64_t{1000000000000000000ull}
                     : static_cast<std::uint64_t>(std::llround(v));
  };
  const double number_density =
      (fcc ? kFccFraction : kRandomFraction) / s.mean_particle_volume_m3();
  if (fcc && s.domain.kind == ShapeKind::box && number_density * s.domain.volume_m3() < 1e15)
    return fcc_box_estimate(s);
  const double f2 = s.bidisperse() ? s.fraction_2 : 0.0;
  const double r1 = 0.5 * s.diameter_m, r2 = 0.5 * s.diameter_2_m;
  // Centres of whole spheres lie in the shape eroded by their radius.
  double particles = number_density * (1.0 - f2) * s.domain.eroded_volume_m3(r1);
  double deep = number_density * (1.0 - f2) * s.domain.eroded_volume_m3(r1 + s.d_max_m());
  if (f2 > 0) {
    particles += number_density * f2 * s.domain.eroded_volume_m3(r2);
    deep += number_density * f2 * s.domain.eroded_volume_m3(r2 + s.d_max_m());
  }
  const double z = fcc ? fcc_coordination(s.bond_tolerance) : random_coordination(s.bond_tolerance);
  const double surface = particles - deep;
  const double beams = 0.5 * z * (deep + kSurfaceBeamShare * surface);
  return {count(particles), count(beams)};
}

std::string mm(double m) {
  std::ostringstream s;
  s << m * 1e3 << " mm";
  return s.str();
}

/// The steps every geometry takes once its spheres are placed: beams by the bond rule, Morton
/// order, the crack cut, free-surface tags. Masses are left to finish_scene.
/// Beams, Morton order, crack cut and surface tags of placed spheres. `times` has the packing
/// stage already; `watch` runs since it ended.
SceneGeometry bond_and_tag(const SceneSpec& spec, const SphereList& spheres, double d_min_m, double d_max_m,
                           const StageMonitor& monitor, SceneSummary::StageTimes times, Stopwatch& watch) {
  SceneGeometry g;
  g.d_min_m = d_min_m;
  g.d_max_m = d_max_m;
  Model model;
  model.particles.resize(0);
  for (const Sphere& s : spheres) model.particles.add(s.centre, s.radius_m, 0.0);
  add_bonds(model.particles, spec.bond_tolerance, model.beams, monitor);
  times.beams_s = watch.lap();
  monitor.poll("sort", 0.0);
  morton_sort(model);
  times.sort_s = watch.lap();
  monitor.poll("finish", 0.0);
  if (spec.crack) g.crack = cut_crack(model, *spec.crack);
  g.free_surface_particles = tag_free_surface(model, spec.domain, d_max_m);
  times.finish_s = watch.lap();
  g.times = times;
  g.particles = std::move(model.particles);
  g.beams = std::move(model.beams);
  return g;
}

}  // namespace

nlohmann::json SceneSummary::to_json() const {
  nlohmann::json j = {{"particles", particles},
                      {"beams", beams},
                      {"weak_beams", weak_beams},
                      {"free_surface_particles", free_surface_particles},
                      {"packing", packing},
                      {"packing_fraction", packing_fraction},
                      {"packing_fraction_global", packing_fraction_global},
                      {"beams_per_particle", beams_per_particle},
                      {"d_min_m", d_min_m},
                      {"d_max_m", d_max_m},
                      {"volume_m3", volume_m3}};
  if (has_crack)
    j["crack"] = {{"beams_removed", crack_beams_removed},
                  {"upper_flank_particles", crack_upper_flank_particles},
                  {"lower_flank_particles", crack_lower_flank_particles},
                  {"area_m2", crack_area_m2}};
  if (!packing_file.is_null()) j["packing_file"] = packing_file;
  return j;
}

SceneEstimate estimate_scene(const nlohmann::json& scene) { return estimate(parse_scene(scene)); }

SceneGeometry build_geometry(const nlohmann::json& scene, std::uint64_t seed, const StageMonitor& monitor) {
  SceneSummary::StageTimes times;
  Stopwatch watch;
  const SceneSpec spec = parse_scene(scene);
  const SceneEstimate guess = estimate(spec);
  // Particle ids are 32-bit; refuse before spending the time to find out.
  if (guess.particles > std::numeric_limits<std::uint32_t>::max() / 2) {
    throw InputError(
        "/scene/particle_diameter_mm",
        "scene needs about " + std::to_string(guess.particles) +
            " particles; allowed at most 2147483647: use larger particles or a smaller shape");
  }

  SphereList spheres;
  if (spec.domain.kind == ShapeKind::disk) {
    spheres = disk_packing(spec.domain, spec.diameter_m);
  } else if (spec.packing == PackingKind::fcc) {
    spheres = fcc_packing(spec.domain, spec.diameter_m);
  } else {
    spheres = deposition_packing(
        spec.domain,
        {spec.diameter_m, spec.bidisperse() ? spec.diameter_2_m : 0.0, spec.fraction_2}, seed,
        nullptr, monitor);
  }
  times.packing_s = watch.lap();
  if (spheres.empty()) {
    throw InputError("/scene/particle_diameter_mm",
                     "no particle of diameter " + mm(spec.d_max_m()) + " fits in the " +
                         spec.domain.name() + " (thinnest part " + mm(spec.domain.thinnest_m()) +
                         "); allowed a smaller diameter");
  }
  return bond_and_tag(spec, spheres, spec.d_min_m(), spec.d_max_m(), monitor, times, watch);
}

SceneGeometry geometry_from_spheres(const nlohmann::json& scene, const ImportedSpheres& imported,
                                    const StageMonitor& monitor) {
  Stopwatch watch;
  const SceneSpec spec = parse_scene(scene);
  const std::string& file = imported.file;
  if (spec.domain.kind == ShapeKind::disk)
    throw InputError("/scene/packing_file",
                     "a disk is one layer of particles the scene builder lays itself; a packing of " +
                         imported.format + " spheres cannot be read into it (a brisance packing file made by "
                         "`brisance pack` can)");
  if (imported.spheres.empty()) throw InputError("/scene/packing_file", file + ": holds no spheres");
  if (imported.spheres.size() > std::numeric_limits<std::uint32_t>::max() / 2)
    throw InputError("/scene/packing_file", file + ": " + std::to_string(imported.spheres.size()) +
                                                " spheres; allowed at most 2147483647");
  double d_min = std::numeric_limits<double>::infinity(), d_max = 0;
  for (std::size_t k = 0; k < imported.spheres.size(); ++k) {
    const Sphere& s = imported.spheres[k];
    if (!(spec.domain.depth(s.centre) > 0)) {
      std::ostringstream m;
      m << file << " line " << imported.lines[k] << ": the sphere centred at (" << s.centre.x * 1e3 << ", "
        << s.centre.y * 1e3 << ", " << s.centre.z * 1e3 << ") mm lies outside the scene's " << spec.domain.name()
        << " (a box spans [0, size_mm] on each axis; a cylinder has its axis on z through x = y = 0 "
           "and spans z in [0, length_mm]); move the packing with scene.packing_offset_mm or "
           "describe the shape it fills";
      throw InputError("/scene/packing_file", m.str());
    }
    d_min = std::min(d_min, 2 * s.radius_m);
    d_max = std::max(d_max, 2 * s.radius_m);
  }
  return bond_and_tag(spec, imported.spheres, d_min, d_max, monitor, SceneSummary::StageTimes{}, watch);
}

Model finish_scene(SceneGeometry geometry, const nlohmann::json& scene, const Material& material,
                   std::uint64_t seed, SceneSummary* summary) {
  Stopwatch watch;
  const SceneSpec spec = parse_scene(scene);
  Model model;
  model.material = material;
  model.particles = std::move(geometry.particles);
  model.beams = std::move(geometry.beams);
  for (std::size_t k = 0; k < model.particles.size(); ++k)
    model.particles.set_density(k, material.density_kg_m3);
  // Drawn after the crack cut, so weak_fraction is a fraction of the beams that stay.
  const std::size_t weak =
      choose_weak_beams(model.beams, material.weak_fraction, material.weak_stiffness_factor, seed);

  model.section.E_Pa = material.E_Pa;
  model.section.G_Pa = material.G_Pa();
  model.section.width_m = spec.beam_width_factor * geometry.d_min_m;

  if (summary) {
    const PackingFraction pf =
        measure_packing_fraction(model.particles, spec.domain, geometry.d_max_m, seed);
    SceneSummary& s = *summary;
    s.times = geometry.times;
    s.times.finish_s += watch.lap();
    s.particles = model.particles.size();
    s.beams = model.beams.size();
    s.weak_beams = weak;
    s.free_surface_particles = geometry.free_surface_particles;
    s.packing_fraction = pf.interior;
    s.packing_fraction_global = pf.global;
    s.beams_per_particle = 2.0 * static_cast<double>(s.beams) / static_cast<double>(s.particles);
    s.d_min_m = geometry.d_min_m;
    s.d_max_m = geometry.d_max_m;
    s.volume_m3 = spec.domain.volume_m3();
    s.packing = spec.packing_name();
    if (spec.crack) {
      s.has_crack = true;
      s.crack_beams_removed = geometry.crack.beams_removed;
      s.crack_upper_flank_particles = geometry.crack.upper_flank;
      s.crack_lower_flank_particles = geometry.crack.lower_flank;
      s.crack_area_m2 = spec.crack->area_m2();
    }
  }
  return model;
}

Model build_scene(const nlohmann::json& scene, const Material& material, std::uint64_t seed,
                  SceneSummary* summary, const StageMonitor& monitor) {
  return finish_scene(build_geometry(scene, seed, monitor), scene, material, seed, summary);
}

}  // namespace brisance
