#include "engine/verify/test_models.h"

#include <algorithm>
#include <cmath>

#include "engine/kernel/stable_timestep.h"
#include "engine/scene/scene_builder.h"

namespace brisance::verify {

Material reference_material() {
  Material m;
  m.weak_fraction = 0;
  return m;
}

void set_section(Model& m, double width_m) {
  m.section.E_Pa = m.material.E_Pa;
  m.section.G_Pa = m.material.G_Pa();
  m.section.width_m = width_m;
}

Bounds centre_bounds(const ParticleStore& p) {
  Bounds b{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
  for (std::size_t i = 0; i < p.size(); ++i) {
    b.lo = {std::min(b.lo.x, p.px[i]), std::min(b.lo.y, p.py[i]), std::min(b.lo.z, p.pz[i])};
    b.hi = {std::max(b.hi.x, p.px[i]), std::max(b.hi.y, p.py[i]), std::max(b.hi.z, p.pz[i])};
  }
  return b;
}

void break_beams_at_random(Model& m, double fraction, std::mt19937_64& rng) {
  std::bernoulli_distribution broken(fraction);
  BeamStore& b = m.beams;
  ParticleStore& p = m.particles;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (!broken(rng)) continue;
    b.intact[k] = 0;
    p.tag[b.i[k]] |= tag::lost_beam;
    p.tag[b.j[k]] |= tag::lost_beam;
  }
  b.compact();
}

void squeeze_about_centre(Model& m, double strain) {
  ParticleStore& p = m.particles;
  const Bounds box = centre_bounds(p);
  const Vec3 c = 0.5 * (box.lo + box.hi);
  for (std::size_t i = 0; i < p.size(); ++i)
    p.set_position(i, c + (1.0 - strain) * (p.position(i) - c));
}

Model two_particles(Vec3 e, double d_m, const Material& mat) {
  Model m;
  m.material = mat;
  m.particles.add({0, 0, 0}, 0.5 * d_m, mat.density_kg_m3);
  m.particles.add(d_m * e, 0.5 * d_m, mat.density_kg_m3);
  m.beams.add(0, 1, d_m, e);
  set_section(m, d_m);
  return m;
}

Model chain(std::size_t n, double d_m, const Material& mat) {
  Model m;
  m.material = mat;
  for (std::size_t k = 0; k < n; ++k)
    m.particles.add({static_cast<double>(k) * d_m, 0, 0}, 0.5 * d_m, mat.density_kg_m3);
  for (std::size_t k = 0; k + 1 < n; ++k)
    m.beams.add(static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k + 1), d_m, {1, 0, 0});
  set_section(m, d_m);
  return m;
}

Model fcc_box(Vec3 size_mm, double d_m, const Material& mat, std::uint64_t seed) {
  nlohmann::json scene = {{"kind", "box"},
                          {"size_mm", {size_mm.x, size_mm.y, size_mm.z}},
                          {"particle_diameter_mm", d_m * 1e3},
                          {"particle_diameter_2_mm", 0.0},
                          {"fraction_2", 0.0},
                          {"packing", "fcc"},
                          {"bond_tolerance", 0.05},
                          {"beam_width_factor", 1.0},
                          {"diameter_mm", 140.0},
                          {"length_mm", 280.0},
                          {"hole_diameter_mm", 0.0}};
  return build_scene(scene, mat, seed, nullptr);
}

Model fcc_block(int cells_x, int cells_y, int cells_z, double d_m, const Material& mat,
                std::uint64_t seed) {
  const double a_mm = d_m * 1e3 * std::sqrt(2.0);
  // Half a cell less than whole cells, so the outer layer of sites is not cut by rounding.
  return fcc_box({cells_x * a_mm, cells_y * a_mm, cells_z * a_mm}, d_m, mat, seed);
}

double beam_dt_crit_s(const Model& m) {
  Adjacency adj;
  adj.build(m.particles.size(), m.beams);
  return stable_timestep(m, adj, 0.0).dt_crit_s;
}

}  // namespace brisance::verify
