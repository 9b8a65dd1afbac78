#pragma once
// Contacts between particles that are not joined by an intact beam (DESIGN §3.4): a linear
// normal spring with a dashpot tuned to the restitution coefficient, and a regularized Coulomb
// friction. Only contact candidates (particles that lost a beam or sit on a free surface) are
// searched; each candidate gathers the force on itself from each neighbour, so no force is
// scattered and the sums are in a fixed order.
//
// Every part of a step runs in fixed blocks (engine/kernel/parallel.h), so the neighbour lists,
// their order and every sum are the same for any thread count. Each list entry remembers the beam
// that joined the pair when the entry was made: beams only ever break, so a pair unbonded then
// stays unbonded, and a bonded one is tested with one load of that beam's `intact` flag instead
// of a walk over both particles' beams; bonded pairs skip the force evaluation altogether.
#include <cstdint>
#include <vector>

#include "engine/common/exact_sum.h"
#include "engine/kernel/contact_grid.h"
#include "engine/model/model.h"

namespace brisance {

struct ContactParameters {
  double stiffness_N_m = 0;   ///< k_n
  double damping_ratio = 0;   ///< ζ, from the restitution coefficient
  double friction = 0;        ///< μ
  /// ζ of a linear spring–dashpot that rebounds with coefficient e: ζ = −ln e / √(π² + ln² e).
  static double damping_ratio_for_restitution(double e);
  static ContactParameters from(const Material& m, double d_min_m);
};

struct ContactStepStats {
  double dissipated_power_W = 0;  ///< dashpot + friction power at this step
  std::size_t active_pairs = 0;   ///< overlapping, unbonded pairs (each counted once)
  /// The same power as an exact sum of the owned members' shares, each pair counted from both
  /// sides (so twice the power): what a run split over ranks adds up.
  ExactSum power_sum_W;
  ContactStepStats& operator+=(const ContactStepStats& o) {
    dissipated_power_W += o.dissipated_power_W;
    active_pairs += o.active_pairs;
    power_sum_W += o.power_sum_W;
    return *this;
  }
};

class Contacts {
 public:
  Contacts(const ContactParameters& params, double skin_m) : params_(params), skin_m_(skin_m) {}

  /// Adds contact forces and torques to the owned particles' accumulators (m.owned; every
  /// candidate of the store, owned or ghost, is a partner). Rebuilds the candidate list and
  /// Verlet neighbour lists when a candidate moved more than half the skin from where the lists
  /// last placed it; candidates that appeared since (beams broke) are inserted instead: only
  /// the space around them is searched, and they join the lists of the members they reach.
  /// Candidates are only ever added when beams break, so the count of tagged particles is redone
  /// only when `beams_broke` says this step broke some.
  ContactStepStats add_forces(Model& m, const Adjacency& adj, bool beams_broke = true);

  /// Elastic energy in the current overlaps, J.
  double elastic_energy(const Model& m, const Adjacency& adj) const;
  /// The owned members' shares of it, each pair counted from both sides (twice the energy), as
  /// an exact sum.
  ExactSum elastic_energy_sum(const Model& m, const Adjacency& adj) const;
  /// The same sum from the pair energies the last add_forces met on its way: the bits of
  /// elastic_energy_sum while the positions are still those add_forces saw (the caller knows).
  ExactSum last_elastic_energy_sum() const;

  /// Σ_i S_i·F_i/m_i + T_i·τ_i/I_i over the candidates, W/s: S_i, T_i the dissipative part
  /// (dashpot, friction) of the contact force and torque on i from the last add_forces, F_i, τ_i
  /// the particle's total force and torque. The leapfrog applies a load in two half kicks, and
  /// a kick's work is exactly its impulse times the mean of the velocities before and after
  /// it; with the power P at the evaluation (half-step velocities) the dissipated work of the
  /// two kicks is (½Δt·P − ⅛Δt²·Q) and (½Δt·P − ⅜Δt²·Q) for this Q (Simulation books them),
  /// exact without damping instead of O(Δt) per collision.
  /// The owned members' terms (m.owned) are added exactly.
  ExactSum dissipative_load_rate_sum(const Model& m) const;

  /// Forgets the lists (the particle ids they hold are stale): the next add_forces rebuilds.
  void reset() {
    tagged_at_build_ = SIZE_MAX;
    member_of_.clear();
    bonds_beam_count_ = SIZE_MAX;
    members_.clear();
    nbr_offset_.assign(1, 0);
    block_nbr_.clear();
    for (auto* v : {&dfx_, &dfy_, &dfz_, &dtx_, &dty_, &dtz_, &energy_}) v->clear();
    touching_.clear();
  }

  /// Members per block of the neighbour search, of its buffers (ListState::block_nbr holds
  /// this many members' entries each) and of the force pass.
  static constexpr std::size_t kSearchBlock = 512;

  /// What survives between steps and decides later steps' bits: the candidate list (ascending
  /// particle id from the last full build, then the inserted candidates in the order they
  /// came), each member's reference position (where the build or its insertion found it) and
  /// neighbour list with the joining beams, and the counters that decide the next rebuild. The
  /// grid, the member index and the per-step buffers are rebuilt from these. (The contact
  /// forces do not depend on this state's history: every touching pair is listed, and each
  /// member sums its partners in ascending id.)
  struct ListState {
    std::vector<std::uint32_t> members;
    std::vector<double> ref_x, ref_y, ref_z;
    std::vector<std::uint32_t> nbr_offset;
    std::vector<std::vector<std::uint32_t>> block_nbr;
    std::vector<std::uint32_t> bond;
    std::uint64_t bonds_beam_count = 0;
    bool beam_ends_ordered = false;
    std::uint64_t rebuilds = 0;
    std::uint64_t tagged_at_build = 0;
    /// f(field) for every field, in one fixed order (a checkpoint writes and reads them so).
    template <class Self, class F>
    static void fields(Self& s, F&& f) {
      f(s.members), f(s.ref_x), f(s.ref_y), f(s.ref_z), f(s.nbr_offset), f(s.block_nbr), f(s.bond);
      f(s.bonds_beam_count), f(s.beam_ends_ordered), f(s.rebuilds), f(s.tagged_at_build);
    }
  };
  ListState list_state() const;
  void restore_list_state(ListState s);

  std::size_t candidates() const { return members_.size(); }
  const ContactParameters& parameters() const { return params_; }
  /// Full builds of the lists, and insertions of new candidates into them.
  std::uint64_t rebuilds() const { return rebuilds_; }
  std::uint64_t insertions() const { return insertions_; }

 private:
  /// f(state field, member) for every ListState field and the member it mirrors.
  template <class State, class Self, class F>
  static void pair_fields(State& s, Self& c, F&& f);
  /// Entry marks in bond_: no intact beam joined the pair at the build, or more than one did.
  static constexpr std::uint32_t kNoBond = UINT32_MAX, kManyBonds = UINT32_MAX - 1;

  /// Member m's neighbour ids (nbr_offset_[m+1] − nbr_offset_[m] of them).
  const std::uint32_t* neighbours(std::size_t m) const {
    const std::size_t b = m / kSearchBlock;
    return block_nbr_[b].data() + (nbr_offset_[m] - nbr_offset_[b * kSearchBlock]);
  }
  /// Never built, or a member moved more than half the skin from its reference position.
  bool needs_rebuild(const ParticleStore& p) const;
  void rebuild(const Model& m, const Adjacency& adj);
  /// Tagged particles that are not members yet, ascending; empty when a member lost its tag
  /// (the lists then need a full build: `ok` false).
  std::vector<std::uint32_t> new_candidates(const ParticleStore& p, bool& ok);
  /// Adds `fresh` (ascending ids, not members) to the lists at their current positions.
  void insert(const Model& m, const Adjacency& adj, const std::vector<std::uint32_t>& fresh);
  /// Bins every member at its reference position.
  void bin_members(const ParticleStore& p);
  /// Appends to `out` the members within r_i + r_j + skin of reference position (x, y, z) of
  /// particle i (radius r), i itself excluded, in ascending id.
  void search(std::uint32_t i, double x, double y, double z, double r,
              std::vector<std::uint32_t>& out) const;
  /// member_of_ for the current members, sized for n particles.
  void index_members(std::size_t n);
  /// Beam ids in bond_ refer to the store as it was; compaction renumbers the beams (and only
  /// it shrinks the store), so the ids are looked up again when the size moved.
  bool bonds_current(const BeamStore& b) const { return bonds_beam_count_ == b.size(); }
  void refresh_bonds(const Model& m, const Adjacency& adj);
  void resolve_bonds(const Model& m, const Adjacency& adj, std::size_t m0, std::size_t m1,
                     bool ends_ordered);
  bool bonded_now(const Model& m, const Adjacency& adj, std::size_t entry, std::uint32_t i,
                  std::uint32_t j, bool bonds_current) const;
  /// Whether the pair (i, j) whose entry holds `k` (a current bond_ value) is bonded now.
  static bool bonded_by(const Model& m, const Adjacency& adj, std::uint32_t k,
                        const std::uint8_t* intact, std::uint32_t i, std::uint32_t j) {
    if (k == kNoBond) return false;  // beams never heal
    if (k == kManyBonds) return adj.bonded(m.beams, i, j);
    return intact[k] != 0;
  }

  /// Per member: the dissipative part of its contact force and torque (last add_forces).
  std::vector<double> dfx_, dfy_, dfz_, dtx_, dty_, dtz_;
  /// Per member: its pairs' elastic energy, and whether it touched any partner (last add_forces).
  std::vector<double> energy_;
  std::vector<std::uint8_t> touching_;

  ContactParameters params_;
  double skin_m_;
  std::vector<std::uint32_t> members_;
  std::vector<double> ref_x_, ref_y_, ref_z_;  ///< member positions at the last build
  /// Neighbour lists as one CSR over the members: member m's entries are [nbr_offset_[m],
  /// nbr_offset_[m+1]); their ids live in the buffer of m's search block (block_nbr_), which
  /// holds the entries of that block's members back to back, so no list is copied or kept twice.
  std::vector<std::uint32_t> nbr_offset_;
  std::vector<std::vector<std::uint32_t>> block_nbr_;
  std::vector<std::uint32_t> bond_;  ///< per entry: the joining beam, or a mark
  std::size_t bonds_beam_count_ = SIZE_MAX;
  bool beam_ends_ordered_ = false;  ///< every beam has i < j (checked when the store changed)
  ContactGrid grid_;
  std::vector<std::uint32_t> block_count_;             ///< scratch: candidates per block
  /// Per particle: its index in members_, or kNotMember (empty: not made yet).
  std::vector<std::uint32_t> member_of_;
  static constexpr std::uint32_t kNotMember = UINT32_MAX;
  std::uint64_t rebuilds_ = 0, insertions_ = 0;
  std::size_t tagged_at_build_ = SIZE_MAX;
};

}  // namespace brisance
