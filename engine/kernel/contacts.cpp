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

bool Contacts::needs_rebuild(const ParticleStore& p) const {
  if (tagged_at_build_ == SIZE_MAX) return true;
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
  index_members(n);

  // Neighbour lists: each block of members searches into its own buffer; the per-member counts
  // are then scanned in member order, so the CSR is the same for any thread count.
  const std::size_t n_search_blocks = (nm + kSearchBlock - 1) / kSearchBlock;
  block_nbr_.resize(n_search_blocks);
  nbr_offset_.assign(nm + 1, 0);
  for_blocks(
      nm,
      [&](std::size_t m0, std::size_t m1) {
        std::vector<std::uint32_t>& out = block_nbr_[m0 / kSearchBlock];
        out.clear();
        for (std::size_t m = m0; m < m1; ++m) {
          const std::uint32_t i = members_[m];
          // A ghost member is only a partner here; its own rank computes its contacts.
          if (!model.owns(i)) continue;
          const std::size_t before = out.size();
          search(i, ref_x_[m], ref_y_[m], ref_z_[m], p.radius[i], out);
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

void Contacts::search(std::uint32_t i, double x, double y, double z, double r,
                      std::vector<std::uint32_t>& out) const {
  const std::size_t before = out.size();
  const std::uint32_t* const gid = grid_.id();
  const double *const gx = grid_.x(), *const gy = grid_.y(), *const gz = grid_.z(),
               *const gr = grid_.r();
  const double skin = skin_m_;
  grid_.for_each_row_near(x, y, z, [&](std::uint32_t s0, std::uint32_t s1) {
    for (std::uint32_t s = s0; s < s1; ++s) {
      const double dx = gx[s] - x, dy = gy[s] - y, dz = gz[s] - z;
      const double cut = r + gr[s] + skin;
      if (dx * dx + dy * dy + dz * dz < cut * cut && gid[s] != i) out.push_back(gid[s]);
    }
  });
  // Ascending partner id: the list, and so every contact sum, does not depend on the grid's
  // origin, extent or cell size, nor on when the list was built or a partner inserted (ghost
  // and owned ids keep the global order, so this is the same order on every rank).
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(before), out.end());
}

void Contacts::index_members(std::size_t n) {
  member_of_.assign(n, kNotMember);
  for_blocks(members_.size(), [&](std::size_t m0, std::size_t m1) {
    for (std::size_t m = m0; m < m1; ++m) member_of_[members_[m]] = static_cast<std::uint32_t>(m);
  });
}

std::vector<std::uint32_t> Contacts::new_candidates(const ParticleStore& p, bool& ok) {
  const std::size_t n = p.size();
  if (member_of_.size() != n) index_members(n);  // after a restore
  struct Found {
    std::vector<std::uint32_t> ids;
    bool lost = false;  // a member that is no candidate any more
    Found& operator+=(const Found& o) {
      ids.insert(ids.end(), o.ids.begin(), o.ids.end());
      lost = lost || o.lost;
      return *this;
    }
  };
  Found f = blocked_reduce<Found>(
      n,
      [&](std::size_t i0, std::size_t i1) {
        Found b;
        for (std::size_t i = i0; i < i1; ++i) {
          const bool tagged = (p.tag[i] & tag::contact_candidate) != 0;
          const bool member = member_of_[i] != kNotMember;
          if (tagged && !member) b.ids.push_back(static_cast<std::uint32_t>(i));
          b.lost = b.lost || (member && !tagged);
        }
        return b;
      },
      kTagBlock);
  ok = !f.lost;
  return std::move(f.ids);
}

void Contacts::bin_members(const ParticleStore& p) {
  const std::size_t nm = members_.size();
  const MemberBounds box = blocked_reduce<MemberBounds>(nm, [&](std::size_t m0, std::size_t m1) {
    MemberBounds bb;
    for (std::size_t m = m0; m < m1; ++m) {
      const double c[3] = {ref_x_[m], ref_y_[m], ref_z_[m]};
      bb.add(c, p.radius[members_[m]]);
    }
    return bb;
  });
  grid_.build(p, members_, ref_x_.data(), ref_y_.data(), ref_z_.data(), box.lo, box.hi,
              2 * box.r_max + skin_m_);
}

void Contacts::insert(const Model& model, const Adjacency& adj,
                      const std::vector<std::uint32_t>& fresh) {
  const ParticleStore& p = model.particles;
  ++insertions_;
  const std::size_t nm0 = members_.size(), k = fresh.size(), nm1 = nm0 + k;
  // The new members, at their current positions (their references from now on).
  members_.insert(members_.end(), fresh.begin(), fresh.end());
  for (auto* v : {&ref_x_, &ref_y_, &ref_z_}) v->resize(nm1);
  for (std::size_t m = nm0; m < nm1; ++m) {
    const std::uint32_t i = members_[m];
    ref_x_[m] = p.px[i]; ref_y_[m] = p.py[i]; ref_z_[m] = p.pz[i];
    member_of_[i] = static_cast<std::uint32_t>(m);
  }
  tagged_at_build_ = nm1;
  bin_members(p);

  // Each new member's neighbours among all members (the pair criterion is symmetric, so the
  // new ones find each other), and the older owned members it reaches, which list it in turn.
  const std::size_t n_fresh_blocks = (k + kSearchBlock - 1) / kSearchBlock;
  std::vector<std::vector<std::uint32_t>> fresh_nbr(n_fresh_blocks);
  std::vector<std::vector<std::uint64_t>> reached(n_fresh_blocks);  // older member << 32 | new id
  std::vector<std::uint32_t> fresh_count(k + 1, 0);
  for_blocks(
      k,
      [&](std::size_t t0, std::size_t t1) {
        std::vector<std::uint32_t>& out = fresh_nbr[t0 / kSearchBlock];
        std::vector<std::uint64_t>& back = reached[t0 / kSearchBlock];
        for (std::size_t t = t0; t < t1; ++t) {
          const std::uint32_t c = fresh[t];
          const std::size_t before = out.size();
          search(c, ref_x_[nm0 + t], ref_y_[nm0 + t], ref_z_[nm0 + t], p.radius[c], out);
          for (std::size_t e = before; e < out.size(); ++e) {
            const std::uint32_t mj = member_of_[out[e]];
            if (mj < nm0 && model.owns(out[e])) back.push_back(std::uint64_t{mj} << 32 | c);
          }
          if (!model.owns(c)) out.resize(before);  // a ghost is only a partner
          fresh_count[t + 1] = static_cast<std::uint32_t>(out.size() - before);
        }
      },
      kSearchBlock);
  std::vector<std::uint64_t> back;
  for (const auto& r : reached) back.insert(back.end(), r.begin(), r.end());
  std::sort(back.begin(), back.end());
  for (std::size_t t = 0; t < k; ++t) fresh_count[t + 1] += fresh_count[t];

  // The new layout: every member's count, scanned in member order; where each older member's
  // gained entries start in `back`.
  std::vector<std::uint32_t> old_offset(nm1 + 1);
  old_offset.swap(nbr_offset_);
  std::vector<std::uint32_t> gained_at(nm0 + 1);
  std::size_t x = 0;
  for (std::size_t m = 0; m < nm0; ++m) {
    gained_at[m] = static_cast<std::uint32_t>(x);
    while (x < back.size() && (back[x] >> 32) == m) ++x;
    nbr_offset_[m + 1] = nbr_offset_[m] + (old_offset[m + 1] - old_offset[m]) +
                         static_cast<std::uint32_t>(x - gained_at[m]);
  }
  gained_at[nm0] = static_cast<std::uint32_t>(x);
  for (std::size_t t = 0; t < k; ++t)
    nbr_offset_[nm0 + t + 1] = nbr_offset_[nm0 + t] + (fresh_count[t + 1] - fresh_count[t]);

  // Each block whose members gained entries, or that holds new members, is laid out again:
  // older entries merged with the gained ones by id (both ascending, never the same id), new
  // members' lists copied; the bonds of new entries looked up, the others carried over.
  std::vector<std::uint32_t> old_bond(nbr_offset_[nm1]);
  old_bond.swap(bond_);
  const bool ordered = beam_ends_ordered_;
  block_nbr_.resize((nm1 + kSearchBlock - 1) / kSearchBlock);
  for_blocks(
      nm1,
      [&](std::size_t m0, std::size_t m1) {
        const std::size_t b = m0 / kSearchBlock;
        const std::size_t old_end = std::min(m1, nm0);
        const bool changed = m1 > nm0 || gained_at[old_end] != gained_at[m0];
        if (!changed) {
          std::copy(old_bond.begin() + old_offset[m0], old_bond.begin() + old_offset[m1],
                    bond_.begin() + nbr_offset_[m0]);
          return;
        }
        const BondView v(model.beams, adj);
        std::vector<std::uint32_t> out(nbr_offset_[m1] - nbr_offset_[m0]);
        const std::uint32_t* const old_nbr = block_nbr_[b].data();
        for (std::size_t m = m0; m < m1; ++m) {
          const std::size_t w0 = nbr_offset_[m] - nbr_offset_[m0];
          std::uint32_t* const ids = out.data() + w0;
          std::uint32_t* const bond = bond_.data() + nbr_offset_[m];
          const std::uint32_t i = members_[m];
          if (m >= nm0) {
            const std::size_t t = m - nm0;
            const std::uint32_t* const src =
                fresh_nbr[t / kSearchBlock].data() +
                (fresh_count[t] - fresh_count[t / kSearchBlock * kSearchBlock]);
            for (std::uint32_t e = 0, ne = fresh_count[t + 1] - fresh_count[t]; e < ne; ++e) {
              ids[e] = src[e];
              bond[e] = joining_beam(v, i, src[e], ordered, kNoBond, kManyBonds);
            }
            continue;
          }
          const std::uint32_t* a = old_nbr + (old_offset[m] - old_offset[m0]);
          const std::uint32_t* const a_end = a + (old_offset[m + 1] - old_offset[m]);
          const std::uint32_t* a_bond = old_bond.data() + old_offset[m];
          std::size_t g = gained_at[m];
          const std::size_t g_end = gained_at[m + 1];
          std::size_t w = 0;
          while (a < a_end || g < g_end) {
            const std::uint32_t gid = g < g_end ? static_cast<std::uint32_t>(back[g]) : UINT32_MAX;
            if (a < a_end && *a < gid) {
              ids[w] = *a++;
              bond[w++] = *a_bond++;
            } else {
              ids[w] = gid;
              bond[w++] = joining_beam(v, i, gid, ordered, kNoBond, kManyBonds);
              ++g;
            }
          }
        }
        block_nbr_[b] = std::move(out);
      },
      kSearchBlock);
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
  return bonded_by(m, adj, bond_[entry], m.beams.intact.data(), i, j);
}


ContactStepStats Contacts::add_forces(Model& m, const Adjacency& adj, bool beams_broke) {
  ParticleStore& p = m.particles;
  if (needs_rebuild(p)) {
    rebuild(m, adj);
  } else if (beams_broke && count_candidates(p) != tagged_at_build_) {
    bool ok = true;
    const std::vector<std::uint32_t> fresh = new_candidates(p, ok);
    if (!ok) {
      rebuild(m, adj);
    } else if (!fresh.empty()) {
      // The new entries' bonds are looked up in the store as it is now.
      if (!bonds_current(m.beams)) refresh_bonds(m, adj);
      insert(m, adj, fresh);
    }
  }
  if (!bonds_current(m.beams)) refresh_bonds(m, adj);
  for (auto* v : {&dfx_, &dfy_, &dfz_, &dtx_, &dty_, &dtz_, &energy_}) v->resize(members_.size());
  touching_.resize(members_.size());
  ContactStepStats s = blocked_reduce<ContactStepStats>(members_.size(), [&](std::size_t m0,
                                                                             std::size_t m1) {
    // Every array through a local pointer (bonded_by takes the intact flags as one): the
    // compiler otherwise reloads each data pointer through the closure for every list entry.
    const double *const px = p.px.data(), *const py = p.py.data(), *const pz = p.pz.data(),
                 *const rad = p.radius.data();
    const std::uint8_t* const intact = m.beams.intact.data();
    const std::uint32_t* const members = members_.data();
    const std::uint32_t* const offset = nbr_offset_.data();
    ContactStepStats block;
    for (std::size_t mi = m0; mi < m1; ++mi) {
      const std::uint32_t i = members[mi];
      Vec3 f, t, fd, td;
      const std::uint32_t* const nb = neighbours(mi);
      const std::uint32_t* const bond = bond_.data() + offset[mi];
      const std::uint32_t entries = offset[mi + 1] - offset[mi];
      const double xi = px[i], yi = py[i], zi = pz[i], ri = rad[i];
      double power = 0, energy = 0;
      std::size_t active = 0;
      // A pair apart or bonded adds nothing, so testing that first skips its force evaluation
      // without changing any sum. The distance test runs branch-free over a run of entries and
      // keeps the near ones in order (whether a neighbour is near is a coin flip for the
      // branch predictor: two thirds of a fracturing run's entries are near but not touching);
      // the rest follow entry by entry, so the sums keep their order.
      constexpr std::uint32_t kRun = 64;
      std::uint32_t near[kRun];
      for (std::uint32_t e0 = 0; e0 < entries; e0 += kRun) {
        const std::uint32_t e1 = std::min(entries, e0 + kRun);
        std::uint32_t n_near = 0;
        for (std::uint32_t e = e0; e < e1; ++e) {
          const std::uint32_t j = nb[e];
          near[n_near] = e;
          n_near += !surely_apart(px[j] - xi, py[j] - yi, pz[j] - zi, ri + rad[j]);
        }
        for (std::uint32_t x = 0; x < n_near; ++x) {
          const std::uint32_t e = near[x], j = nb[e];
          if (bonded_by(m, adj, bond[e], intact, i, j)) continue;
          const PairLoad l = pair_load(p, params_, i, j);
          if (!l.touching) continue;
          f += l.force_i;
          t += l.torque_i;
          power += l.power_W;
          energy += l.energy_J;
          ++active;
          fd += l.dissipative_force_i;
          td += l.dissipative_torque_i;
        }
      }
      block.active_pairs += active;
      block.power_sum_W += power;
      energy_[mi] = energy;
      touching_[mi] = active > 0;
      p.fx[i] += f.x; p.fy[i] += f.y; p.fz[i] += f.z;
      p.tx[i] += t.x; p.ty[i] += t.y; p.tz[i] += t.z;
      dfx_[mi] = fd.x; dfy_[mi] = fd.y; dfz_[mi] = fd.z;
      dtx_[mi] = td.x; dty_[mi] = td.y; dtz_[mi] = td.z;
    }
    return block;
  }, kSearchBlock);
  // Each pair was visited from both sides.
  s.dissipated_power_W = 0.5 * s.power_sum_W.value();
  s.active_pairs /= 2;
  return s;
}

ExactSum Contacts::dissipative_load_rate_sum(const Model& m) const {
  const ParticleStore& p = m.particles;
  // Local pointers: the exact sum's out-of-line add would otherwise make the compiler reload
  // every array's data pointer for each member.
  const std::uint8_t* const touching = touching_.data();
  const std::uint32_t* const members = members_.data();
  const double *const dfx = dfx_.data(), *const dfy = dfy_.data(), *const dfz = dfz_.data(),
               *const dtx = dtx_.data(), *const dty = dty_.data(), *const dtz = dtz_.data();
  const double *const fx = p.fx.data(), *const fy = p.fy.data(), *const fz = p.fz.data(),
               *const tx = p.tx.data(), *const ty = p.ty.data(), *const tz = p.tz.data(),
               *const im = p.inv_mass.data(), *const ii = p.inv_inertia.data();
  const std::size_t own0 = m.owned.begin, own1 = m.owned_end();
  return blocked_reduce<ExactSum>(dfx_.size(), [&](std::size_t m0, std::size_t m1) {
    ExactSum q;
    for (std::size_t mi = m0; mi < m1; ++mi) {
      // Without a touching pair the dissipative loads are exactly zero, so is the term, and an
      // exact sum skips it anyway: not gathering the particle's loads changes no bit.
      if (!touching[mi]) continue;
      const std::uint32_t i = members[mi];
      if (i < own0 || i >= own1) continue;  // Model::owns
      q += im[i] * (dfx[mi] * fx[i] + dfy[mi] * fy[i] + dfz[mi] * fz[i]) +
           ii[i] * (dtx[mi] * tx[i] + dty[mi] * ty[i] + dtz[mi] * tz[i]);
    }
    return q;
  }, kSearchBlock);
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
  }, kSearchBlock);
}

ExactSum Contacts::last_elastic_energy_sum() const {
  return blocked_reduce<ExactSum>(energy_.size(), [&](std::size_t m0, std::size_t m1) {
    ExactSum sum;
    for (std::size_t mi = m0; mi < m1; ++mi) sum += energy_[mi];
    return sum;
  }, kSearchBlock);
}

double Contacts::elastic_energy(const Model& m, const Adjacency& adj) const {
  return 0.5 * elastic_energy_sum(m, adj).value();
}

}  // namespace brisance
