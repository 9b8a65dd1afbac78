#include "engine/kernel/contacts.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/kernel/contact_pair.h"
#include "engine/kernel/parallel.h"

namespace brisance {

double ContactParameters::damping_ratio_for_restitution(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

ContactParameters ContactParameters::from(const Material& m, double d_min_m) {
  return {m.contact_stiffness_factor * m.E_Pa * d_min_m,
          damping_ratio_for_restitution(m.restitution), m.friction};
}

namespace {
/// Members of the candidate collection are counted and gathered in blocks of this many
/// particles; the neighbour search works in blocks of kSearchBlock members (small, so that the
/// few thousand candidates of a small scene still split over the threads). Neither size changes
/// a result: both only decide which thread writes which part of an output laid out in order.
constexpr std::size_t kTagBlock = 16384;

struct AnyFlag {
  bool set = false;
  AnyFlag& operator+=(const AnyFlag& o) {
    set = set || o.set;
    return *this;
  }
};

/// Axis-aligned bounds and largest radius of the members (min and max are exact in any order).
struct MemberBounds {
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                  -std::numeric_limits<double>::max()};
  double r_max = 0;
  void add(const double c[3], double r) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
    r_max = std::max(r_max, r);
  }
  MemberBounds& operator+=(const MemberBounds& o) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], o.lo[a]);
      hi[a] = std::max(hi[a], o.hi[a]);
    }
    r_max = std::max(r_max, o.r_max);
    return *this;
  }
};

std::size_t count_candidates(const ParticleStore& p) {
  return blocked_reduce<std::size_t>(
      p.size(),
      [&](std::size_t i0, std::size_t i1) {
        std::size_t n = 0;
        for (std::size_t i = i0; i < i1; ++i) n += (p.tag[i] & tag::contact_candidate) != 0;
        return n;
      },
      kTagBlock);
}

/// Raw views of what the bond lookup reads (the loop is short and runs per list entry, so the
/// vectors' data pointers are loaded once, not per beam).
struct BondView {
  const std::uint32_t* first;
  const std::uint32_t* order;  ///< nullptr when the owner order is the identity
  const std::uint32_t* j;
  const std::uint8_t* intact;
  BondView(const BeamStore& b, const Adjacency& adj)
      : first(adj.first.data()),
        order(adj.order.empty() ? nullptr : adj.order.data()),
        j(b.j.data()),
        intact(b.intact.data()) {}

  /// The intact beam that `owner` owns towards `other`; kNone if none, kMany if several.
  std::uint32_t owned_towards(std::uint32_t owner, std::uint32_t other, std::uint32_t found,
                              std::uint32_t kNone, std::uint32_t kMany) const {
    for (std::uint32_t x = first[owner], x1 = first[owner + 1]; x < x1; ++x) {
      const std::uint32_t k = order ? order[x] : x;
      if (j[k] != other || !intact[k]) continue;
      if (found != kNone) return kMany;
      found = k;
    }
    return found;
  }
};

/// The intact beam joining a and b, kNone if there is none, kMany if there are several. A beam is
/// owned by its i end; BeamStore keeps i < j (add, renumber), so when `ends_ordered` says the
/// store holds to that, only the smaller id's beams need a look.
std::uint32_t joining_beam(const BondView& v, std::uint32_t a, std::uint32_t b, bool ends_ordered,
                           std::uint32_t kNone, std::uint32_t kMany) {
  if (ends_ordered) return a < b ? v.owned_towards(a, b, kNone, kNone, kMany)
                                 : v.owned_towards(b, a, kNone, kNone, kMany);
  const std::uint32_t found = v.owned_towards(a, b, kNone, kNone, kMany);
  return found == kMany ? kMany : v.owned_towards(b, a, found, kNone, kMany);
}

bool ends_ordered(const BeamStore& b) {
  return !blocked_reduce<AnyFlag>(b.size(), [&](std::size_t k0, std::size_t k1) {
            AnyFlag reversed;
            for (std::size_t k = k0; k < k1; ++k) reversed.set = reversed.set || b.i[k] >= b.j[k];
            return reversed;
          }).set;
}
}  // namespace

bool Contacts::needs_rebuild(const ParticleStore& p, bool beams_broke) const {
  if (tagged_at_build_ == SIZE_MAX) return true;
  if (beams_broke && count_candidates(p) != tagged_at_build_) return true;
  const double lim2 = 0.25 * skin_m_ * skin_m_;
  return blocked_reduce<AnyFlag>(members_.size(), [&](std::size_t m0, std::size_t m1) {
           AnyFlag moved;
           for (std::size_t m = m0; m < m1 && !moved.set; ++m) {
             const std::uint32_t i = members_[m];
             const double dx = p.px[i] - ref_x_[m], dy = p.py[i] - ref_y_[m],
                          dz = p.pz[i] - ref_z_[m];
             moved.set = dx * dx + dy * dy + dz * dz > lim2;
           }
           return moved;
         }).set;
}

void Contacts::rebuild(const Model& model, const Adjacency& adj) {
  const ParticleStore& p = model.particles;
  ++rebuilds_;
  // Candidates in ascending id: count per block of particles, scan, gather in parallel.
  const std::size_t n = p.size(), n_tag_blocks = (n + kTagBlock - 1) / kTagBlock;
  block_count_.assign(n_tag_blocks + 1, 0);
  for_blocks(
      n,
      [&](std::size_t i0, std::size_t i1) {
        std::uint32_t c = 0;
        for (std::size_t i = i0; i < i1; ++i) c += (p.tag[i] & tag::contact_candidate) != 0;
        block_count_[i0 / kTagBlock + 1] = c;
      },
      kTagBlock);
  for (std::size_t b = 0; b < n_tag_blocks; ++b) block_count_[b + 1] += block_count_[b];
  const std::size_t nm = block_count_.back();
  members_.resize(nm);
  ref_x_.resize(nm);
  ref_y_.resize(nm);
  ref_z_.resize(nm);
  tagged_at_build_ = nm;
  const MemberBounds box = blocked_reduce<MemberBounds>(
      n,
      [&](std::size_t i0, std::size_t i1) {
        MemberBounds bb;
        std::size_t w = block_count_[i0 / kTagBlock];
        for (std::size_t i = i0; i < i1; ++i) {
          if (!(p.tag[i] & tag::contact_candidate)) continue;
          const double c[3] = {p.px[i], p.py[i], p.pz[i]};
          members_[w] = static_cast<std::uint32_t>(i);
          ref_x_[w] = c[0]; ref_y_[w] = c[1]; ref_z_[w] = c[2];
          bb.add(c, p.radius[i]);
          ++w;
        }
        return bb;
      },
      kTagBlock);
  grid_.build(p, members_, box.lo, box.hi, 2 * box.r_max + skin_m_);

  // Neighbour lists: each block of members searches into its own buffer, each member's
  // neighbours in ascending cell order (the grid's rows); the per-member counts are then scanned
  // in member order, so the CSR is the same for any thread count.
  const std::size_t n_search_blocks = (nm + kSearchBlock - 1) / kSearchBlock;
  block_nbr_.resize(n_search_blocks);
  nbr_offset_.assign(nm + 1, 0);
  const std::uint32_t* const gid = grid_.id();
  const double *const gx = grid_.x(), *const gy = grid_.y(), *const gz = grid_.z(),
               *const gr = grid_.r();
  const double skin = skin_m_;
  for_blocks(
      nm,
      [&](std::size_t m0, std::size_t m1) {
        std::vector<std::uint32_t>& out = block_nbr_[m0 / kSearchBlock];
        out.clear();
        for (std::size_t m = m0; m < m1; ++m) {
          const std::uint32_t i = members_[m];
          // A ghost member is only a partner here; its own rank computes its contacts.
          if (!model.owns(i)) continue;
          const double xi = p.px[i], yi = p.py[i], zi = p.pz[i], ri = p.radius[i];
          const std::size_t before = out.size();
          grid_.for_each_row_near(xi, yi, zi, [&](std::uint32_t s0, std::uint32_t s1) {
            for (std::uint32_t s = s0; s < s1; ++s) {
              const double dx = gx[s] - xi, dy = gy[s] - yi, dz = gz[s] - zi;
              const double cut = ri + gr[s] + skin;
              if (dx * dx + dy * dy + dz * dz < cut * cut && gid[s] != i) out.push_back(gid[s]);
            }
          });
          // Ascending partner id: the list, and so every contact sum, does not depend on the
          // grid's origin, extent or cell size, nor on when the list was built (ghost and owned
          // ids keep the global order, so this is the same order on every rank).
          std::sort(out.begin() + before, out.end());
          nbr_offset_[m + 1] = static_cast<std::uint32_t>(out.size() - before);
        }
      },
      kSearchBlock);
  for (std::size_t m = 0; m < nm; ++m) nbr_offset_[m + 1] += nbr_offset_[m];
  bond_.resize(nbr_offset_.back());
  if (!bonds_current(model.beams)) beam_ends_ordered_ = ends_ordered(model.beams);
  const bool ordered = beam_ends_ordered_;
  for_blocks(
      nm,
      [&](std::size_t m0, std::size_t m1) { resolve_bonds(model, adj, m0, m1, ordered); },
      kSearchBlock);
  bonds_beam_count_ = model.beams.size();
}

void Contacts::resolve_bonds(const Model& model, const Adjacency& adj, std::size_t m0,
                             std::size_t m1, bool ordered) {
  const BondView v(model.beams, adj);
  for (std::size_t m = m0; m < m1; ++m) {
    const std::uint32_t i = members_[m];
    const std::uint32_t* const nb = neighbours(m);
    std::uint32_t* const bond = bond_.data() + nbr_offset_[m];
    for (std::uint32_t e = 0, n = nbr_offset_[m + 1] - nbr_offset_[m]; e < n; ++e)
      bond[e] = joining_beam(v, i, nb[e], ordered, kNoBond, kManyBonds);
  }
}

void Contacts::refresh_bonds(const Model& model, const Adjacency& adj) {
  beam_ends_ordered_ = ends_ordered(model.beams);
  const bool ordered = beam_ends_ordered_;
  for_blocks(
      members_.size(),
      [&](std::size_t m0, std::size_t m1) { resolve_bonds(model, adj, m0, m1, ordered); },
      kSearchBlock);
  bonds_beam_count_ = model.beams.size();
}

bool Contacts::bonded_now(const Model& m, const Adjacency& adj, std::size_t entry,
                          std::uint32_t i, std::uint32_t j, bool bonds_current) const {
  if (!bonds_current) return adj.bonded(m.beams, i, j);
  const std::uint32_t k = bond_[entry];
  if (k == kNoBond) return false;  // beams never heal
  if (k == kManyBonds) return adj.bonded(m.beams, i, j);
  return m.beams.intact[k] != 0;
}


ContactStepStats Contacts::add_forces(Model& m, const Adjacency& adj, bool beams_broke) {
  ParticleStore& p = m.particles;
  if (needs_rebuild(p, beams_broke)) rebuild(m, adj);
  if (!bonds_current(m.beams)) refresh_bonds(m, adj);
  for (auto* v : {&dfx_, &dfy_, &dfz_, &dtx_, &dty_, &dtz_}) v->resize(members_.size());
  const double *const px = p.px.data(), *const py = p.py.data(), *const pz = p.pz.data(),
               *const rad = p.radius.data();
  ContactStepStats s = blocked_reduce<ContactStepStats>(members_.size(), [&](std::size_t m0,
                                                                             std::size_t m1) {
    ContactStepStats block;
    for (std::size_t mi = m0; mi < m1; ++mi) {
      const std::uint32_t i = members_[mi];
      Vec3 f, t, fd, td;
      const std::uint32_t* const nb = neighbours(mi);
      const double xi = px[i], yi = py[i], zi = pz[i], ri = rad[i];
      double power = 0;
      for (std::uint32_t s = nbr_offset_[mi]; s < nbr_offset_[mi + 1]; ++s) {
        const std::uint32_t j = nb[s - nbr_offset_[mi]];
        // A pair apart or bonded adds nothing, so testing that first skips its force
        // evaluation without changing any sum.
        if (surely_apart(px[j] - xi, py[j] - yi, pz[j] - zi, ri + rad[j])) continue;
        if (bonded_now(m, adj, s, i, j, true)) continue;
        const PairLoad l = pair_load(p, params_, i, j);
        if (!l.touching) continue;
        f += l.force_i;
        t += l.torque_i;
        power += l.power_W;
        ++block.active_pairs;
        fd += l.dissipative_force_i;
        td += l.dissipative_torque_i;
      }
      block.power_sum_W += power;
      p.fx[i] += f.x; p.fy[i] += f.y; p.fz[i] += f.z;
      p.tx[i] += t.x; p.ty[i] += t.y; p.tz[i] += t.z;
      dfx_[mi] = fd.x; dfy_[mi] = fd.y; dfz_[mi] = fd.z;
      dtx_[mi] = td.x; dty_[mi] = td.y; dtz_[mi] = td.z;
    }
    return block;
  });
  // Each pair was visited from both sides.
  s.dissipated_power_W = 0.5 * s.power_sum_W.value();
  s.active_pairs /= 2;
  return s;
}

ExactSum Contacts::dissipative_load_rate_sum(const Model& m) const {
  const ParticleStore& p = m.particles;
  return blocked_reduce<ExactSum>(dfx_.size(), [&](std::size_t m0, std::size_t m1) {
    ExactSum q;
    for (std::size_t mi = m0; mi < m1; ++mi) {
      const std::uint32_t i = members_[mi];
      if (!m.owns(i)) continue;
      q += p.inv_mass[i] * (dfx_[mi] * p.fx[i] + dfy_[mi] * p.fy[i] + dfz_[mi] * p.fz[i]) +
           p.inv_inertia[i] * (dtx_[mi] * p.tx[i] + dty_[mi] * p.ty[i] + dtz_[mi] * p.tz[i]);
    }
    return q;
  });
}

ExactSum Contacts::elastic_energy_sum(const Model& m, const Adjacency& adj) const {
  const std::size_t nm = members_.size();
  const ParticleStore& p = m.particles;
  // Called between steps, possibly right after a compaction renumbered the beams.
  const bool current = bonds_current(m.beams);
  return blocked_reduce<ExactSum>(nm, [&](std::size_t m0, std::size_t m1) {
    ExactSum sum;
    for (std::size_t mi = m0; mi < m1; ++mi) {
      const std::uint32_t i = members_[mi];
      const std::uint32_t* const nb = neighbours(mi);
      double e = 0;
      for (std::uint32_t s = nbr_offset_[mi]; s < nbr_offset_[mi + 1]; ++s) {
        const std::uint32_t j = nb[s - nbr_offset_[mi]];
        if (surely_apart(p.px[j] - p.px[i], p.py[j] - p.py[i], p.pz[j] - p.pz[i],
                         p.radius[i] + p.radius[j]))
          continue;
        if (bonded_now(m, adj, s, i, j, current)) continue;
        const PairLoad l = pair_load(m.particles, params_, i, j);
        if (l.touching) e += l.energy_J;
      }
      sum += e;
    }
    return sum;
  });
}

double Contacts::elastic_energy(const Model& m, const Adjacency& adj) const {
  return 0.5 * elastic_energy_sum(m, adj).value();
}

}  // namespace brisance
