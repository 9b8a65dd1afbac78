// Quiet boundary: a plane P pulse in a long FCC bar reflects fully from a free end and hardly
// at all from an end with ρc-matched dashpots.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/common/error.h"
#include "engine/kernel/beam_forces.h"
#include "engine/kernel/simulation.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/loads/point_force.h"
#include "engine/loads/quiet_boundary.h"
#include "engine/verify/test_models.h"
#include "engine/verify/wave_bar.h"
#include "tests/loads/load_fixtures.h"

namespace brisance {
namespace {

constexpr double kD = 1e-4;

enum class End { free, quiet };

struct Reflection {
  double coefficient = 0;        ///< reflected / incident peak of the station-averaged v_z
  double absorbed_fraction = 0;  ///< −(quiet work) / (work of the source)
  double c_lattice = 0, c_reference = 0;
};

/// cross×cross×cells FCC bar, a sin² force pulse pulse_cells long on the z = 0 face, a station at
/// mid length; the far end is free or quiet (dashpots on the particles within `layer_depth` of it).
Reflection run_bar(End end, double layer_depth_m, int cells = 80, int cross = 3,
                   int pulse_cells = 20) {
  Model m = verify::fcc_block(cross, cross, cells, kD, verify::reference_material());
  ParticleStore& p = m.particles;
  const double a = kD * std::sqrt(2.0);
  // Reference speed as in the wave_speed verification: c² = Σ k_b Δz_b² / Σ m.
  double k_dz2 = 0, mass = 0, zmin = 1e300, zmax = -1e300;
  for (std::size_t b = 0; b < m.beams.size(); ++b) {
    const double dz = m.beams.rest_length[b] * m.beams.az[b];
    k_dz2 += beam_stiffness(m.section, m.beams.rest_length[b], m.beams.stiffness_factor[b]).axial *
             dz * dz;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    mass += p.mass(i);
    zmin = std::min(zmin, p.pz[i]);
    zmax = std::max(zmax, p.pz[i]);
  }
  Reflection out;
  out.c_reference = std::sqrt(k_dz2 / mass);
  out.c_lattice = lattice_p_wave_speed_m_s(m);
  const double c = out.c_lattice;
  const double tau = pulse_cells * a / c;
  std::vector<std::uint32_t> source, station;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    if (p.pz[i] < zmin + 0.25 * a) source.push_back(i);
    if (std::abs(p.pz[i] - (zmin + 0.5 * cells * a)) < 0.25 * a) station.push_back(i);
  }
  Adjacency adj;
  adj.build(p.size(), m.beams);
  Simulation sim(
      m,
      {.dt_s = 0.5 * stable_timestep(m, adj, 0.0).dt_crit_s, .fracture = false, .contacts = false});
  const double F0 = 1e-3;
  auto src = std::make_unique<PointForces>(source, [&](double t, std::size_t) {
    const double s = t < tau ? std::sin(M_PI * t / tau) : 0.0;
    return Vec3{0, 0, F0 * s * s};
  });
  const PointForces* src_view = src.get();
  sim.add_load(std::move(src));
  const QuietBoundary* quiet_view = nullptr;
  if (end == End::quiet) {
    // Impedance per unit length of the bar: mass per length × c. The bar has 2·cells layers
    // a/2 apart, so its lattice length is cells·a; any face area with the matching bulk
    // density gives the same dashpots.
    SurfaceFace face = box_face(p, 2, true, layer_depth_m);
    face.area_m2 = cross * cross * a * a;
    QuietImpedance z;
    z.bulk_density_kg_m3 = mass / (cells * a) / face.area_m2;
    z.p_wave_speed_m_s = c;
    auto q = std::make_unique<QuietBoundary>(QuietBoundary::plane(face, z));
    quiet_view = q.get();
    sim.add_load(std::move(q));
  }
  sim.start();
  // Windows at the station (mid length): the incident pulse passes by t_incident_end, the one
  // reflected at the far end arrives after t_reflected; the source end's echo comes later.
  const double t_incident_end = 0.5 * cells * a / c + tau + 5 * a / c;
  const double t_reflected = 1.5 * cells * a / c - 5 * a / c;
  const double t_stop = 1.5 * cells * a / c + tau + 5 * a / c;
  double incident = 0, reflected = 0;
  while (sim.time_s() < t_stop) {
    sim.step();
    const double t = sim.time_s();
    if (t > t_incident_end && t < t_reflected) continue;
    double v = 0;
    for (std::uint32_t i : station) v += p.vz[i];
    v /= station.size();
    if (t <= t_incident_end)
      incident = std::max(incident, v);
    else if (std::abs(v) > std::abs(reflected))
      reflected = v;
  }
  out.coefficient = reflected / incident;
  if (quiet_view) out.absorbed_fraction = -quiet_view->work_J() / src_view->work_J();
  std::printf(
      "[quiet boundary] %s end (layer depth %.2f d): reflected/incident = %+.4f, absorbed %.3f of "
      "the "
      "source work; %zu particles, %llu steps; c estimate / reference = %.4f\n",
      end == End::free ? "free" : "quiet", layer_depth_m / kD, out.coefficient,
      out.absorbed_fraction, p.size(), static_cast<unsigned long long>(sim.steps()),
      out.c_lattice / out.c_reference);
  return out;
}

TEST(QuietBoundary, LatticeSpeedEstimateMatchesTheFccReference) {
  Model m = verify::fcc_block(6, 6, 6, kD, verify::reference_material());
  // Equal for w = d (isotropic beams) in the bulk; the free faces' missing beams make the
  // estimate a little low (−2 % for a 3³-cell block, less for larger ones).
  EXPECT_NEAR(lattice_p_wave_speed_m_s(m) / verify::axial_wave_speed_z_m_s(m), 1.0, 0.015);
}

TEST(QuietBoundary, FreeEndReflectsTheWholePulseQuietEndAlmostNothing) {
  const Reflection free_end = run_bar(End::free, 0);
  const Reflection quiet_end = run_bar(End::quiet, 0.25 * kD);  // the last layer
  EXPECT_GT(free_end.coefficient, 0.9);  // same-sign velocity: tension returns from a free end
  EXPECT_LT(free_end.coefficient, 1.1);
  EXPECT_LT(std::abs(quiet_end.coefficient), 0.1);
  EXPECT_GT(quiet_end.absorbed_fraction, 0.9);
  EXPECT_LE(quiet_end.absorbed_fraction, 1.0 + 1e-9);
}

TEST(QuietBoundary, TwoLayerDashpotsAbsorbToo) {
  // One particle diameter deep (the mantle default) takes in the last two FCC layers.
  const Reflection r = run_bar(End::quiet, kD);
  EXPECT_LT(std::abs(r.coefficient), 0.1);
}

TEST(QuietBoundary, MantleSelectsTheOuterLayerAndDampsRadially) {
  ParticleStore p;
  test::add_rings(p, 5e-3, 24, 4, 1e-3);
  const std::vector<std::uint32_t> outer = test::add_rings(p, 9.5e-3, 48, 4, 1e-3);
  QuietMantleSettings s;
  s.outer_radius_m = 10e-3;
  s.impedance.p_wave_speed_m_s = 3000;
  const QuietBoundary q = QuietBoundary::mantle(p, s);
  EXPECT_EQ(q.particles(), outer);
  const double area = 2 * M_PI * 10e-3 * 4e-3 / outer.size();
  EXPECT_NEAR(q.eta_normal_N_s_m(), s.impedance.bulk_density_kg_m3 * 3000 * area, 1e-12);
  // A radial velocity is opposed along the normal, a tangential one with the shear share.
  QuietBoundary qq = q;
  const std::uint32_t i = outer[0];
  const Vec3 rhat = (1.0 / std::hypot(p.px[i], p.py[i])) * Vec3{p.px[i], p.py[i], 0};
  p.set_velocity(i, 2.0 * rhat + Vec3{0, 0, 1});
  test::clear_forces(p);
  qq.apply(0, p);
  const Vec3 f{p.fx[i], p.fy[i], p.fz[i]};
  EXPECT_NEAR(dot(f, rhat), -2.0 * q.eta_normal_N_s_m(), 1e-12);
  EXPECT_NEAR(f.z, -q.eta_tangential_N_s_m(), 1e-12);
  EXPECT_NEAR(q.eta_tangential_N_s_m() / q.eta_normal_N_s_m(), 1 / std::sqrt(2.0), 1e-12);
  // Tag selection.
  for (std::uint32_t k : outer) p.tag[k] |= tag::quiet;
  s.use_quiet_tag = true;
  s.outer_radius_m = 1.0;  // ignored with tags
  EXPECT_EQ(QuietBoundary::mantle(p, s).particles(), outer);
}

TEST(QuietBoundary, RejectsMissingWaveSpeed) {
  ParticleStore p;
  test::add_rings(p, 9.5e-3, 48, 2, 1e-3);
  QuietMantleSettings s;
  s.outer_radius_m = 10e-3;
  try {
    QuietBoundary::mantle(p, s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/load/quiet/p_wave_speed_m_s");
  }
}

}  // namespace
}  // namespace brisance
