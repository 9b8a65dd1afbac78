#include "engine/kernel/simulation.h"

#include <algorithm>
#include <cmath>

#include "engine/common/error.h"
#include "engine/kernel/leapfrog.h"
#include "engine/kernel/parallel.h"

namespace brisance {

double min_diameter_m(const ParticleStore& p) {
  double r = 0;
  for (double x : p.radius)
    if (x > 0 && (r == 0 || x < r)) r = x;  // zero radii: padding of a rank's local store
  return 2 * r;
}

namespace {
double contact_d_min(const Model& m, const SimulationSettings& s) {
  return s.contact_d_min_m > 0 ? s.contact_d_min_m : min_diameter_m(m.particles);
}
}  // namespace

Simulation::Simulation(Model& model, const SimulationSettings& settings)
    : model_(model),
      settings_(settings),
      contacts_(ContactParameters::from(model.material, contact_d_min(model, settings)),
                settings.neighbor_skin_m > 0 ? settings.neighbor_skin_m
                                             : 0.2 * contact_d_min(model, settings)) {
  if (!(settings_.dt_s > 0)) throw RunError("Simulation: time step must be positive");
  adj_.build(model_.particles.size(), model_.beams);
  if (model_.material.bond_damping_per_s > 0) bond_damping_.resize(model_.particles.size());
}

void Simulation::add_load(std::unique_ptr<Load> load) { loads_.push_back(std::move(load)); }

void Simulation::compute_forces() {
  const BeamPassTotals s =
      beam_pass(model_, adj_, settings_.fracture && started_,
                settings_.contacts ? contacts_.parameters().stiffness_N_m : 0.0, &bond_damping_,
                &beam_scratch_, energy_requested_);
  beam_energy_J_ = s.elastic_energy_J;
  beam_energy_summed_ = energy_requested_;
  energy_requested_ = false;
  if (exchange_) exchange_->refresh_ghost_tags(model_);
  contact_onset_J_ += s.contact_onset_J;
  broken_total_ += s.newly_broken;
  broken_since_compact_ += s.newly_broken;
  broken_energy_J_ += s.broken_energy_J;
  broken_power_W_ += s.broken_power_W;
  if (settings_.contacts) {
    // The last evaluation's loads just had their first half kick; see
    // Contacts::dissipative_load_rate for the two kicks' shares. The first step's kick starts
    // from start()'s full-step velocities, hence its smaller weight (1/8 instead of 3/8).
    if (started_) {
      contact_power_kicks_W_ += contact_power_W_;
      for (int k = steps_ == 1 ? 1 : 3; k > 0; --k) contact_rate_eighths_ += contact_rate_;
    }
    contact_power_W_ =
        contacts_.add_forces(model_, adj_, contacts_may_change(s.newly_broken)).power_sum_W;
  }
  for (auto& l : loads_) l->apply(time_s_, model_.particles);
  if (settings_.contacts) contact_rate_ = contacts_.dissipative_load_rate_sum(model_);
  forces_current_ = true;
}

void Simulation::renumber(const ParticleRenumbering& r) {
  forces_current_ = false;
  adj_.build(model_.particles.size(), model_.beams);
  if (!bond_damping_.fx.empty()) bond_damping_.resize(model_.particles.size());
  contacts_.reset();
  for (auto& l : loads_) l->renumber(r, model_);
}

void Simulation::start() {
  energy_requested_ = true;  // the account that opens the balance follows at once
  compute_forces();
  started_ = true;
  const EnergyAccount e = energy();
  initial_total_J_ = e.total_J();
  energy_scale_J_ = std::max(e.mechanical_J(), 0.0);
}

namespace {

using HalfKickLosses = Simulation::KickLosses;

/// Half kick of particle i; `first` marks the step's first half (damp, then kick), else the
/// second (kick, then damp). Returns the kinetic energy the exact decay v ← g v removed, and,
/// with `bond` (the bond damping part of the force), the work that part did in the kick.
template <bool kBondDamped>
inline HalfKickLosses half_kick(ParticleStore& p, const BondDampingSums* bond, std::size_t i,
                                double h, double g, bool damped, bool first) {
  const double im = p.inv_mass[i], ii = p.inv_inertia[i];
  if (im == 0) {
    p.vx[i] = p.vy[i] = p.vz[i] = 0;
  }
  if (ii == 0) {
    p.wx[i] = p.wy[i] = p.wz[i] = 0;
  }
  if (im == 0 && ii == 0) return {};
  auto damp = [&]() {
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    const double w2 = p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i];
    p.vx[i] *= g; p.vy[i] *= g; p.vz[i] *= g;
    p.wx[i] *= g; p.wy[i] *= g; p.wz[i] *= g;
    return 0.5 * (1 - g * g) * ((im > 0 ? v2 / im : 0) + (ii > 0 ? w2 / ii : 0));
  };
  HalfKickLosses lost;
  if (damped && first) lost.mass_damping_J = damp();
  const Vec3 v0 = p.velocity(i), w0 = p.angular_velocity(i);
  p.vx[i] += h * im * p.fx[i]; p.vy[i] += h * im * p.fy[i]; p.vz[i] += h * im * p.fz[i];
  p.wx[i] += h * ii * p.tx[i]; p.wy[i] += h * ii * p.ty[i]; p.wz[i] += h * ii * p.tz[i];
  if constexpr (kBondDamped)
    lost.bond_damping_J =
        -bond_damping_kick_work_J(*bond, i, h, v0, w0, p.velocity(i), p.angular_velocity(i));
  if (damped && !first) lost.mass_damping_J = damp();
  return lost;
}

}  // namespace

Simulation::KickSums Simulation::kick(double factor) {
  // factor > 0: first half kick (damp, then kick); factor < 0 marks the second (kick, then damp).
  ParticleStore& p = model_.particles;
  const double h = 0.5 * settings_.dt_s;
  const double c = model_.material.damping_per_s;
  const double g = std::exp(-c * h);
  const bool first = factor > 0;
  const BondDampingSums* bond = bond_damping_.fx.empty() ? nullptr : &bond_damping_;
  return blocked_reduce_in<KickSums, KickLosses>(
      model_.owned_begin(), model_.owned_end(), [&](std::size_t b0, std::size_t b1) {
        KickLosses lost;
        if (bond)
          for (std::size_t i = b0; i < b1; ++i)
            lost += half_kick<true>(p, bond, i, h, g, c > 0, first);
        else if (c > 0)
          for (std::size_t i = b0; i < b1; ++i)
            lost += half_kick<false>(p, bond, i, h, g, c > 0, first);
        else
          undamped_half_kicks(p, b0, b1, h);  // nothing lost: the sums stay zero
        return lost;
      });
}

Simulation::KickSums Simulation::kick_drift() {
  // The first half kick and the drift block by block, while the block's arrays are in cache
  // (same arithmetic per particle as a kick followed by a drift, so the same bits).
  ParticleStore& p = model_.particles;
  const double dt = settings_.dt_s, h = 0.5 * dt;
  const double c = model_.material.damping_per_s;
  const double g = std::exp(-c * h);
  const BondDampingSums* bond = bond_damping_.fx.empty() ? nullptr : &bond_damping_;
  return blocked_reduce_in<KickSums, KickLosses>(
      model_.owned_begin(), model_.owned_end(), [&](std::size_t b0, std::size_t b1) {
        KickLosses lost;
        if (bond)
          for (std::size_t i = b0; i < b1; ++i) lost += half_kick<true>(p, bond, i, h, g, c > 0, true);
        else if (c > 0)
          for (std::size_t i = b0; i < b1; ++i) lost += half_kick<false>(p, bond, i, h, g, c > 0, true);
        else
          undamped_half_kicks(p, b0, b1, h);  // nothing lost: the sums stay zero
        // Each particle's drift reads only its own kicked velocities: the block's drift after
        // its kicks gives the bits of kick-then-drift per particle, and vectorizes.
        drift_particles(p, b0, b1, dt);
        return lost;
      });
}

void Simulation::compact_beams() {
  model_.beams.compact();
  adj_.build(model_.particles.size(), model_.beams);
  broken_since_compact_ = 0;
}

void Simulation::step() {
  if (!started_) start();
  forces_current_ = false;  // the drift moves what the last passes saw
  const KickSums first = kick_drift();
  damping_dissipated_J_ += first.mass_damping_J;
  bond_damping_dissipated_J_ += first.bond_damping_J;
  time_s_ += settings_.dt_s;
  ++steps_;
  if (exchange_)
    if (const std::optional<ParticleRenumbering> moved = exchange_->refresh_ghosts(model_))
      renumber(*moved);
  compute_forces();
  const KickSums second = kick(-1);
  damping_dissipated_J_ += second.mass_damping_J;
  bond_damping_dissipated_J_ += second.bond_damping_J;
  if (settings_.contacts) {  // the new loads' second half kick
    contact_power_kicks_W_ += contact_power_W_;
    contact_rate_eighths_ += contact_rate_;
  }
  // Compaction renumbers beams, so it happens between steps, when no per-beam result is live.
  if (settings_.compact_every_steps > 0 && steps_ % settings_.compact_every_steps == 0 &&
      broken_since_compact_ > 0)
    compact_beams();
}

EnergyAccount Simulation::energy() {
  const ParticleStore& p = model_.particles;
  // Translational and rotational kinetic energy in one pass over the velocities.
  struct Kinetic {
    double translational = 0, rotational = 0;
  };
  struct KineticSums {
    ExactSum translational, rotational;
    KineticSums& operator+=(const Kinetic& o) {
      translational += o.translational;
      rotational += o.rotational;
      return *this;
    }
  };
  const KineticSums k = blocked_reduce_in<KineticSums, Kinetic>(
      model_.owned_begin(), model_.owned_end(), [&](std::size_t b0, std::size_t b1) {
        Kinetic s;
        for (std::size_t i = b0; i < b1; ++i) {
          if (p.inv_mass[i] > 0)
            s.translational +=
                0.5 * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]) / p.inv_mass[i];
          if (p.inv_inertia[i] > 0)
            s.rotational += 0.5 * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]) /
                            p.inv_inertia[i];
        }
        return s;
      });
  // Every account this rank holds, then their sums over the ranks, in one exchange.
  enum : std::size_t {
    kTranslational, kRotational, kBeam, kContact, kDamping, kBondDamping, kContactPower,
    kContactRate,
    kBroken, kBrokenPower, kOnset, kBrokenCount, kLoads
  };
  std::vector<ExactSum> sums(kLoads + loads_.size());
  sums[kTranslational] = k.translational;
  sums[kRotational] = k.rotational;
  // What the last passes met on their way, while nothing has moved since them.
  sums[kBeam] = forces_current_ && beam_energy_summed_ ? beam_energy_J_
                                                        : owned_beam_elastic_energy(model_, adj_);
  if (settings_.contacts)
    sums[kContact] = forces_current_ ? contacts_.last_elastic_energy_sum()
                                     : contacts_.elastic_energy_sum(model_, adj_);
  sums[kDamping] = damping_dissipated_J_;
  sums[kBondDamping] = bond_damping_dissipated_J_;
  sums[kContactPower] = contact_power_kicks_W_;
  sums[kContactRate] = contact_rate_eighths_;
  sums[kBroken] = broken_energy_J_;
  sums[kBrokenPower] = broken_power_W_;
  sums[kOnset] = contact_onset_J_;
  sums[kBrokenCount] = ExactSum(static_cast<double>(broken_total_));
  for (std::size_t l = 0; l < loads_.size(); ++l) sums[kLoads + l] = loads_[l]->work();
  if (exchange_) exchange_->sum(sums);
  broken_total_all_ranks_ = static_cast<std::uint64_t>(sums[kBrokenCount].value());

  const double h = settings_.dt_s;
  EnergyAccount e;
  e.kinetic_translational_J = sums[kTranslational].value();
  e.kinetic_rotational_J = sums[kRotational].value();
  e.beam_elastic_J = sums[kBeam].value();
  e.contact_J = 0.5 * sums[kContact].value();  // each pair was summed from both sides
  e.damping_dissipated_J = sums[kDamping].value();
  e.bond_damping_dissipated_J = sums[kBondDamping].value();
  e.contact_dissipated_J =
      0.25 * h * sums[kContactPower].value() - 0.125 * h * h * sums[kContactRate].value();
  e.broken_beams_J = sums[kBroken].value() + 0.5 * h * sums[kBrokenPower].value();
  e.contact_onset_J = sums[kOnset].value();
  for (std::size_t l = 0; l < loads_.size(); ++l) e.external_work_J += sums[kLoads + l].value();
  if (started_) {
    // The scale is what was put in (initial energy, external work), never the current
    // mechanical energy: a diverging run must not grow its own yardstick.
    energy_scale_J_ =
        std::max(energy_scale_J_, std::abs(e.external_work_J) + e.contact_onset_J);
    const double scale = energy_scale_J_ > 0 ? energy_scale_J_ : 1.0;
    e.balance_error = std::abs(e.total_J() - initial_total_J_) / scale;
  }
  return e;
}

bool Simulation::state_finite() const {
  const ParticleStore& p = model_.particles;
  double s = 0;
  for (std::size_t i = model_.owned_begin(); i < model_.owned_end(); ++i)
    s += p.px[i] + p.py[i] + p.pz[i] + p.vx[i] + p.vy[i] + p.vz[i];
  const bool finite = std::isfinite(s);
  return exchange_ ? exchange_->all(finite) : finite;
}

}  // namespace brisance
