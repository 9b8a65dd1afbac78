// The post-peak push's scopes: all_particles pushes everyone, bonded_only leaves freed debris
// alone, crack_faces pushes the two faces of an open crack connected to the hole apart and
// nothing else; each scope's work is the force times the displacement it drove.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/common/error.h"
#include "engine/kernel/simulation.h"
#include "engine/loads/post_peak_push.h"
#include "engine/verify/test_models.h"

namespace brisance {
namespace {

/// A row of particles along +x from the hole wall (x = R + d/2 …), chained by beams, plus a
/// second, separate row at y = 5 mm (not touching the hole).
struct Rows {
  Model m;
  static constexpr double R = 5e-3, d = 1e-3;
  static constexpr int n = 8;
  Rows() {
    Material mat = verify::reference_material();
    m.material = mat;
    for (int row = 0; row < 2; ++row)
      for (int k = 0; k < n; ++k)
        m.particles.add({R + 0.5 * d + k * d, row * 5e-3, 0}, 0.5 * d, mat.density_kg_m3);
    for (int row = 0; row < 2; ++row)
      for (int k = 0; k + 1 < n; ++k)
        m.beams.add(row * n + k, row * n + k + 1, d, {1, 0, 0});
    verify::set_section(m, d);
  }
  std::vector<std::uint32_t> all() const {
    std::vector<std::uint32_t> v(m.particles.size());
    for (std::uint32_t i = 0; i < v.size(); ++i) v[i] = i;
    return v;
  }
  PostPeakPush push(PostPeakScope scope) const {
    return PostPeakPush(m.particles, scope, 1e6, all(), std::vector<double>(all().size(), 0.0),
                        1e-5, &m.beams, m.material.strain_threshold,
                        PostPeakRegion{0, 0, R, d});
  }
};

void clear(ParticleStore& p) {
  std::fill(p.fx.begin(), p.fx.end(), 0.0);
  std::fill(p.fy.begin(), p.fy.end(), 0.0);
  std::fill(p.fz.begin(), p.fz.end(), 0.0);
}

TEST(PostPeakScope, AllParticlesPushesEveryoneRadially) {
  Rows r;
  PostPeakPush load = r.push(PostPeakScope::all_particles);
  clear(r.m.particles);
  load.apply(0, r.m.particles);
  EXPECT_EQ(load.pushed(), r.m.particles.size());
  const double f = 1e6 * M_PI * 0.25 * Rows::d * Rows::d;
  EXPECT_NEAR(r.m.particles.fx[0], f, 1e-12 * f);
}

TEST(PostPeakScope, BondedOnlySkipsFreedParticles) {
  Rows r;
  // Free the last particle of the first row: its only beam is broken.
  r.m.beams.intact[Rows::n - 2] = 0;
  PostPeakPush load = r.push(PostPeakScope::bonded_only);
  clear(r.m.particles);
  load.apply(0, r.m.particles);
  EXPECT_EQ(load.pushed(), r.m.particles.size() - 1);
  EXPECT_EQ(r.m.particles.fx[Rows::n - 1], 0.0);
  EXPECT_GT(r.m.particles.fx[Rows::n - 2], 0.0);
}

TEST(PostPeakScope, CrackFacesPushOnlyOpenCracksThatReachTheHole) {
  Rows r;
  ParticleStore& p = r.m.particles;
  // Open the bond 2–3 of the row at the hole and the bond 10–11 of the far row by 1 µm each
  // (strain 1e-3 > 2 ε_crit): shift everything beyond the cut outwards.
  for (int k = 3; k < Rows::n; ++k) p.px[k] += 1e-6;
  for (int k = Rows::n + 3; k < 2 * Rows::n; ++k) p.px[k] += 1e-6;
  PostPeakPush load = r.push(PostPeakScope::crack_faces);
  clear(p);
  load.apply(0, p);
  // The crack 2–3 is dry: its faces are two and three diameters out, beyond the wall reach
  // R + d, and no face particle links it to the wall.
  EXPECT_EQ(load.pushed(), 0u);
  // Open 0–1 as well (a crack from the hole wall): faces 0, 1, 2, 3, one surface (1 and 2 are
  // bonded), wet through 0. The far row's crack stays dry.
  for (int k = 1; k < Rows::n; ++k) p.px[k] += 1e-6;
  PostPeakPush wet = r.push(PostPeakScope::crack_faces);
  clear(p);
  wet.apply(0, p);
  EXPECT_EQ(wet.pushed(), 4u);
  const double f = 1e6 * M_PI * 0.25 * Rows::d * Rows::d;
  // Each face is pushed away from its open partner.
  EXPECT_NEAR(p.fx[0], -f, 1e-12 * f);
  EXPECT_NEAR(p.fx[1], f, 1e-12 * f);
  EXPECT_NEAR(p.fx[2], -f, 1e-12 * f);
  EXPECT_NEAR(p.fx[3], f, 1e-12 * f);
  EXPECT_EQ(p.fx[4], 0.0);
  for (int k = Rows::n; k < 2 * Rows::n; ++k) EXPECT_EQ(p.fx[k], 0.0) << k;
}

TEST(PostPeakScope, WorkIsForceTimesDisplacement) {
  Rows r;
  ParticleStore& p = r.m.particles;
  PostPeakPush load = r.push(PostPeakScope::all_particles);
  const double f = 1e6 * M_PI * 0.25 * Rows::d * Rows::d;
  double moved = 0;
  for (int s = 0; s < 10; ++s) {
    clear(p);
    load.apply(s * 1e-7, p);
    for (std::size_t i = 0; i < p.size(); ++i) p.px[i] += 1e-7;  // everyone moves +x
    moved += 1e-7;
  }
  clear(p);
  load.apply(1e-6, p);
  // Row 0 is pushed along +x (radial) over `moved`; row 1's radial direction tilts slightly.
  EXPECT_GT(load.work_J(), Rows::n * f * moved);
  EXPECT_LT(load.work_J(), 2 * Rows::n * f * moved);
}

}  // namespace
}  // namespace brisance

namespace brisance {
namespace {

TEST(PostPeakScope, OverRanksAllParticlesKeepsItsPartAndTheOthersRefuse) {
  Rows r;
  // Keep the second half of the particles, renumbered from 0 (what a rank's part looks like).
  ParticleRenumbering keep;
  keep.new_index.assign(r.m.particles.size(), ParticleRenumbering::kDropped);
  for (std::uint32_t i = Rows::n; i < r.m.particles.size(); ++i) keep.new_index[i] = i - Rows::n;
  PostPeakPush all = r.push(PostPeakScope::all_particles);
  all.renumber(keep, r.m);
  clear(r.m.particles);
  all.apply(0, r.m.particles);
  EXPECT_EQ(all.pushed(), static_cast<std::size_t>(Rows::n));
  for (const PostPeakScope scope : {PostPeakScope::bonded_only, PostPeakScope::crack_faces}) {
    PostPeakPush p = r.push(scope);
    try {
      p.renumber(keep, r.m);
      ADD_FAILURE() << "split accepted";
    } catch (const RunError& e) {
      EXPECT_NE(std::string(e.what()).find("post_scope"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("one rank"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace brisance
