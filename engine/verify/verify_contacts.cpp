// Contact, fragment and determinism verification.
#include <algorithm>
#include <cmath>
#include <map>
#include <omp.h>
#include <sstream>

#include "engine/analysis/fit_api.h"
#include "engine/api/run_job.h"
#include "engine/api/verification.h"
#include "engine/kernel/simulation.h"
#include "engine/kernel/stable_timestep.h"
#include "engine/verify/cases.h"
#include "engine/verify/test_models.h"

namespace brisance::verify {

VerificationResult restitution() {
  VerificationResult r = started("restitution", "rebound / approach speed for e = 0.5 (and 0.9)");
  double worst = 0, measured_05 = 0;
  std::ostringstream note;
  for (double e : {0.5, 0.9}) {
    Material mat = reference_material();
    mat.restitution = e;
    const double d = 1e-4;
    Model m;
    m.material = mat;
    m.particles.add({0, 0, 0}, 0.5 * d, mat.density_kg_m3);
    m.particles.add({1.2 * d, 0, 0}, 0.5 * d, mat.density_kg_m3);
    for (auto& t : m.particles.tag) t |= tag::free_surface;
    set_section(m, d);
    const double v0 = 0.1;
    m.particles.set_velocity(0, {v0, 0, 0});
    m.particles.set_velocity(1, {-v0, 0, 0});
    Adjacency adj;
    adj.build(2, m.beams);
    const ContactParameters cp = ContactParameters::from(mat, d);
    // Fine steps so the collision is resolved by ~1000 steps: the case tests the contact law,
    // not the time discretization.
    const double dt = 0.05 * stable_timestep(m, adj, cp.stiffness_N_m, cp.damping_ratio).dt_crit_s;
    Simulation sim(m, {.dt_s = dt, .fracture = false, .contacts = true});
    sim.start();
    for (int s = 0; s < 2000000; ++s) {
      sim.step();
      const double gap = m.particles.px[1] - m.particles.px[0] - d;
      if (gap > 0.1 * d && m.particles.vx[1] > m.particles.vx[0]) break;
    }
    const double ratio = (m.particles.vx[1] - m.particles.vx[0]) / (2 * v0);
    if (e == 0.5) measured_05 = ratio;
    worst = std::max(worst, std::abs(ratio / e - 1));
    note << "e=" << e << ": " << ratio << "; ";
  }
  conclude(r, measured_05, 0.5, worst, 0.02, worst <= 0.02);
  r.note = note.str() + "linear spring–dashpot, head-on";
  return r;
}

VerificationResult fragments() {
  VerificationResult r = started("fragments", "pieces found / pieces cut (sizes must match exactly)");
  const double d = 1e-4;
  Model m = fcc_block(6, 6, 6, d, reference_material());
  const ParticleStore& p = m.particles;
  const Bounds box = centre_bounds(p);
  // Two cutting planes placed between lattice layers (offset a quarter layer from the middle)
  // and a column of particles freed completely: 4 blocks plus single-particle fragments.
  const double a = d * std::sqrt(2.0);
  const double cut_x = 0.5 * (box.lo.x + box.hi.x) + 0.25 * a,
               cut_y = 0.5 * (box.lo.y + box.hi.y) + 0.25 * a;
  auto piece = [&](std::size_t i) { return (p.px[i] > cut_x ? 1 : 0) + (p.py[i] > cut_y ? 2 : 0); };
  std::vector<bool> freed(p.size(), false);
  std::size_t n_freed = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.px[i] < box.lo.x + 0.1 * a && p.py[i] < box.lo.y + 0.1 * a) freed[i] = true, ++n_freed;
  for (std::size_t k = 0; k < m.beams.size(); ++k) {
    const auto i = m.beams.i[k], j = m.beams.j[k];
    if (piece(i) != piece(j) || freed[i] || freed[j]) m.beams.intact[k] = 0;
  }
  std::map<int, std::uint64_t> expected_blocks;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!freed[i]) ++expected_blocks[piece(i)];
  std::vector<std::uint64_t> expected;
  for (auto& [k, n] : expected_blocks) expected.push_back(n);
  for (std::size_t f = 0; f < n_freed; ++f) expected.push_back(1);
  std::sort(expected.begin(), expected.end());
  const analysis::FragmentLabels labels = analysis::label_fragments(
      p.size(), m.beams.i.data(), m.beams.j.data(), m.beams.intact.data(), m.beams.size());
  std::vector<std::uint64_t> got = labels.size;
  std::sort(got.begin(), got.end());
  conclude(r, static_cast<double>(got.size()), static_cast<double>(expected.size()),
           got == expected ? 0.0 : 1.0, 0, got == expected);
  std::ostringstream note;
  note << "4 blocks of " << expected_blocks[0] << "/" << expected_blocks[1] << "/"
       << expected_blocks[2] << "/" << expected_blocks[3] << " particles + " << n_freed
       << " singles; " << (r.passed ? "all sizes match" : "SIZES DIFFER");
  r.note = note.str();
  return r;
}

VerificationResult determinism_threads() {
  VerificationResult r = started("determinism_threads", "result hash, 2 threads vs 1 thread (1 = identical)");
  const nlohmann::json job = {
      {"name", "determinism"},
      {"seed", 5},
      {"scene", {{"kind", "box"}, {"size_mm", {1.2, 1.2, 1.2}}, {"particle_diameter_mm", 0.1},
                 {"packing", "random"}}},
      {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 2000}}},
      {"run", {{"t_end_us", 3.0}}},
      {"analysis", {{"fit", "none"}}}};
  auto fingerprint = [&](int threads) {
    RunControl c;
    c.threads = threads;
    nlohmann::json res = run_job(job, c);
    nlohmann::json keep = {{"fragments", res["fragments"]}, {"energy", res["energy"]},
                           {"steps", res["timing"]["steps"]}, {"state_hash", res["state_hash"]}};
    return keep.dump();
  };
  const std::string one = fingerprint(1), two = fingerprint(2);
  conclude(r, one == two ? 1.0 : 0.0, 1.0, one == two ? 0.0 : 1.0, 0, one == two);
  r.note = "random packing under expansion (fractures and contacts); compares fragments, "
           "energies and the bitwise state hash";
  return r;
}

}  // namespace brisance::verify
