#pragma once
// Small hand-built models for the verification cases: two bonded particles, a chain, and FCC
// blocks built through the scene builder.
#include <cstdint>
#include <random>

#include <nlohmann/json.hpp>

#include "engine/model/model.h"

namespace brisance::verify {

/// Material of the seed (E = 19.7 GPa, ρ = 2400 kg/m³) without weak beams.
Material reference_material();

/// Two particles of diameter d joined by one beam along unit direction e, length L0 = d.
Model two_particles(Vec3 e, double d_m, const Material& mat);

/// n particles on the x axis at spacing d, neighbours joined by beams.
Model chain(std::size_t n, double d_m, const Material& mat);

/// FCC packing of one particle size d in a box of the given size, through build_scene, every
/// scene field explicit (beam width w = d, bond tolerance 0.05) so scene defaults do not move it.
Model fcc_box(Vec3 size_mm, double d_m, const Material& mat, std::uint64_t seed = 1);

/// FCC box of the given cell counts (cube side a = d√2).
Model fcc_block(int cells_x, int cells_y, int cells_z, double d_m, const Material& mat,
                std::uint64_t seed = 1);

/// Breaks each beam with probability `fraction` (draws from `rng`, one per beam), tags both ends
/// as contact candidates (lost_beam) and compacts the broken beams away.
void break_beams_at_random(Model& m, double fraction, std::mt19937_64& rng);

/// Moves every particle towards the centre of the centres' bounds by the factor (1 − strain).
void squeeze_about_centre(Model& m, double strain);

/// Axis-aligned bounds of the particle centres.
struct Bounds {
  Vec3 lo, hi;
};
Bounds centre_bounds(const ParticleStore& p);

/// Critical time step of the intact beams alone (Lanczos; no contact bound).
double beam_dt_crit_s(const Model& m);

/// Finalizes section constants for a hand-built model (w = d_min, G from ν).
void set_section(Model& m, double width_m);

}  // namespace brisance::verify
