#include "engine/parallel/halo.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/common/error.h"
#include "engine/parallel/bytes.h"

namespace brisance::parallel {

namespace {

/// Axis-aligned bounds of particle centres (empty: lo > hi).
struct Box {
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest(),
                  std::numeric_limits<double>::lowest()};
  bool empty() const { return lo[0] > hi[0]; }
  void add(double x, double y, double z) {
    const double c[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  }
  void add(const Box& b) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], b.lo[a]);
      hi[a] = std::max(hi[a], b.hi[a]);
    }
  }
};

/// Squared gap between two boxes (0 when they overlap); symmetric in its arguments, so both
/// ranks of a pair take the same decision.
double gap2(const Box& a, const Box& b) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double g = std::max({0.0, a.lo[k] - b.hi[k], b.lo[k] - a.hi[k]});
    s += g * g;
  }
  return s;
}

double gap2(const Box& b, double x, double y, double z) {
  const double c[3] = {x, y, z};
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double g = std::max({0.0, b.lo[k] - c[k], c[k] - b.hi[k]});
    s += g * g;
  }
  return s;
}

/// A cube of side `width` of the halo search, by integer coordinates.
struct CellKey {
  std::int32_t x, y, z;
  auto operator<=>(const CellKey&) const = default;
};

CellKey cell_of(double x, double y, double z, double inv_cell) {
  auto c = [inv_cell](double v) {
    const double f = std::floor(v * inv_cell);
    return static_cast<std::int32_t>(std::clamp(f, -2.0e9, 2.0e9));
  };
  return {c(x), c(y), c(z)};
}

/// A cell with the box of the particles in it.
struct Cell {
  CellKey key;
  Box box;
};

/// What a new ghost receives: its global id, state and constants.
struct GhostRecord {
  std::uint64_t global;
  double state[kStateDoubles];
  double inv_mass, inv_inertia, radius;
  std::uint32_t tag;
  std::uint16_t region;
};

/// The state arrays in the order of GhostRecord::state and of the per-step messages.
std::vector<double>* state_array(ParticleStore& p, std::size_t k) {
  std::vector<double>* a[kStateDoubles] = {&p.px, &p.py, &p.pz, &p.vx, &p.vy, &p.vz, &p.qw,
                                           &p.qx, &p.qy, &p.qz, &p.wx, &p.wy, &p.wz};
  return a[k];
}

GhostRecord record_of(ParticleStore& p, std::size_t i, std::uint64_t global) {
  GhostRecord r{};
  r.global = global;
  for (std::size_t k = 0; k < kStateDoubles; ++k) r.state[k] = (*state_array(p, k))[i];
  r.inv_mass = p.inv_mass[i];
  r.inv_inertia = p.inv_inertia[i];
  r.radius = p.radius[i];
  r.tag = p.tag[i];
  r.region = p.region[i];
  return r;
}

void store_record(ParticleStore& p, std::size_t i, const GhostRecord& r) {
  for (std::size_t k = 0; k < kStateDoubles; ++k) (*state_array(p, k))[i] = r.state[k];
  p.inv_mass[i] = r.inv_mass;
  p.inv_inertia[i] = r.inv_inertia;
  p.radius[i] = r.radius;
  p.tag[i] = r.tag;
  p.region[i] = r.region;
}

std::size_t round_up(std::size_t n, std::size_t block) { return (n + block - 1) / block * block; }

}  // namespace

std::uint64_t Halo::local_of(std::uint64_t g) const {
  if (g >= global_begin && g < global_begin + owned_count) return owned_begin + (g - global_begin);
  const auto it = std::lower_bound(ghost_global.begin(), ghost_global.end(), g);
  if (it == ghost_global.end() || *it != g) return kNone;
  const std::size_t k = static_cast<std::size_t>(it - ghost_global.begin());
  return k < lower_count ? pad() + k : owned_end() + (k - lower_count);
}

std::uint64_t Halo::global_of(std::size_t k) const {
  if (k < pad()) return kNone;
  if (k < owned_begin) return ghost_global[k - pad()];
  if (k < owned_end()) return global_begin + (k - owned_begin);
  return ghost_global[lower_count + (k - owned_end())];
}

std::uint64_t Halo::sent_per_step() const {
  std::uint64_t n = 0;
  for (const auto& s : send_local) n += s.size();
  return n;
}

GlobalBeamEnds global_beam_ends(const Halo& halo, const BeamStore& b) {
  GlobalBeamEnds e;
  e.i.resize(b.size());
  e.j.resize(b.size());
  for (std::size_t k = 0; k < b.size(); ++k) {
    e.i[k] = halo.global_of(b.i[k]);
    e.j[k] = halo.global_of(b.j[k]);
  }
  return e;
}

ParticleRenumbering build_halo(Comm& comm, const Partition& part, Halo& halo, Model& m,
                               const GlobalBeamEnds& ends, double width_m) {
  ParticleStore& p = m.particles;
  const int me = comm.rank(), ranks = comm.size();
  const std::size_t block = part.block_particles;
  const std::size_t ob = halo.owned_begin, n_owned = halo.owned_count;
  const std::uint64_t g0 = halo.global_begin;
  const double width2 = width_m * width_m;

  // 1. The owned particles by cell (cubes of side `width`), each cell with the box of its
  //    particles; every rank's box.
  const double inv_cell = 1.0 / width_m;
  std::vector<std::pair<CellKey, std::uint32_t>> by_cell(n_owned);
  for (std::size_t q = 0; q < n_owned; ++q)
    by_cell[q] = {cell_of(p.px[ob + q], p.py[ob + q], p.pz[ob + q], inv_cell),
                  static_cast<std::uint32_t>(q)};
  std::sort(by_cell.begin(), by_cell.end());
  std::vector<Cell> cells;              // ascending key
  std::vector<std::size_t> cell_first;  // into by_cell, size cells+1
  Box mine;
  for (std::size_t e = 0; e < by_cell.size(); ++e) {
    if (e == 0 || by_cell[e].first != by_cell[e - 1].first) {
      cells.push_back({by_cell[e].first, Box{}});
      cell_first.push_back(e);
    }
    const std::size_t q = ob + by_cell[e].second;
    cells.back().box.add(p.px[q], p.py[q], p.pz[q]);
    mine.add(p.px[q], p.py[q], p.pz[q]);
  }
  cell_first.push_back(by_cell.size());
  const std::vector<Box> rank_boxes =
      from_bytes<Box>(comm.all_gather(to_bytes(std::vector<Box>{mine})));

  // 2. Candidate neighbours: ranks within reach, and the owners of beam partners (made
  //    symmetric, so both sides of every pair take part in the same messages).
  std::vector<int> want(ranks, 0);
  for (int s = 0; s < ranks; ++s)
    if (s != me && !rank_boxes[s].empty() && gap2(mine, rank_boxes[s]) <= width2) want[s] = 1;
  for (std::size_t k = 0; k < ends.i.size(); ++k)
    for (std::uint64_t g : {ends.i[k], ends.j[k]}) {
      const int s = part.owner(g);
      if (s != me) want[s] = 1;
    }
  const std::vector<int> wanted_by = comm.all_to_all(want);
  std::vector<int> candidates;
  for (int s = 0; s < ranks; ++s)
    if (want[s] || wanted_by[s]) candidates.push_back(s);
  const std::size_t np = candidates.size();

  // 3. To each candidate, our cells within reach of its box.
  std::vector<std::vector<std::byte>> out(np);
  for (std::size_t k = 0; k < np; ++k) {
    std::vector<Cell> near;
    for (const Cell& c : cells)
      if (gap2(c.box, rank_boxes[candidates[k]]) <= width2) near.push_back(c);
    out[k] = to_bytes(near);
  }
  const std::vector<std::vector<std::byte>> in = comm.exchange(candidates, out);

  // 4. What each candidate needs of ours: owned particles within reach of one of its cells
  //    (a partner within `width` sits in one of the 27 cells around), and the owned ends of the
  //    beams that join us.
  std::vector<int> peer_index(ranks, -1);
  for (std::size_t k = 0; k < np; ++k) peer_index[candidates[k]] = static_cast<int>(k);
  std::vector<std::vector<std::uint32_t>> send_owned(np);  // owned offsets
  std::vector<const Box*> near;
  for (std::size_t k = 0; k < np; ++k) {
    const std::vector<Cell> theirs = from_bytes<Cell>(in[k]);  // ascending key
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (gap2(cells[c].box, rank_boxes[candidates[k]]) > width2) continue;
      near.clear();
      const CellKey& key = cells[c].key;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const CellKey n{key.x + dx, key.y + dy, key.z + dz};
            const auto it =
                std::lower_bound(theirs.begin(), theirs.end(), n,
                                 [](const Cell& a, const CellKey& b) { return a.key < b; });
            if (it != theirs.end() && it->key == n && gap2(cells[c].box, it->box) <= width2)
              near.push_back(&it->box);
          }
      if (near.empty()) continue;
      for (std::size_t e = cell_first[c]; e < cell_first[c + 1]; ++e) {
        const std::size_t q = ob + by_cell[e].second;
        for (const Box* b : near)
          if (gap2(*b, p.px[q], p.py[q], p.pz[q]) <= width2) {
            send_owned[k].push_back(by_cell[e].second);
            break;
          }
      }
    }
  }
  auto owned_index = [&](std::uint64_t g) -> std::int64_t {
    return g >= g0 && g < g0 + n_owned ? static_cast<std::int64_t>(g - g0) : -1;
  };
  for (std::size_t k = 0; k < ends.i.size(); ++k) {
    const std::int64_t a = owned_index(ends.i[k]), c = owned_index(ends.j[k]);
    if (a >= 0 && c < 0)
      send_owned[peer_index[part.owner(ends.j[k])]].push_back(static_cast<std::uint32_t>(a));
    if (c >= 0 && a < 0)
      send_owned[peer_index[part.owner(ends.i[k])]].push_back(static_cast<std::uint32_t>(c));
  }
  for (auto& list : send_owned) {  // ascending, once each: the global order
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }

  // 5. The records of the new ghosts, both ways.
  for (std::size_t k = 0; k < np; ++k) {
    std::vector<GhostRecord> recs;
    recs.reserve(send_owned[k].size());
    for (std::uint32_t q : send_owned[k]) recs.push_back(record_of(p, ob + q, g0 + q));
    out[k] = to_bytes(recs);
  }
  const std::vector<std::vector<std::byte>> got = comm.exchange(candidates, out);
  // The neighbours proper: candidates that send or receive something (both sides see the same).
  std::vector<std::vector<GhostRecord>> ghosts;
  std::vector<std::vector<std::uint32_t>> sends;
  std::vector<int> peers;
  std::size_t n_lower = 0, n_upper = 0;
  for (std::size_t k = 0; k < np; ++k) {
    std::vector<GhostRecord> recs = from_bytes<GhostRecord>(got[k]);
    if (recs.empty() && send_owned[k].empty()) continue;
    (candidates[k] < me ? n_lower : n_upper) += recs.size();
    peers.push_back(candidates[k]);
    ghosts.push_back(std::move(recs));
    sends.push_back(std::move(send_owned[k]));
  }
  send_owned = std::move(sends);
  const std::size_t n_peers = peers.size();

  // 6. The new layout. The owned range keeps its local place while the lower ghosts fit before
  //    it, so what holds owned ids (loads) rarely needs renumbering.
  // A quarter more room than needed now, for the halo to grow into.
  const std::size_t L = halo.owned_begin >= n_lower && halo.owned_begin > 0
                            ? halo.owned_begin
                            : round_up(n_lower + n_lower / 4, block);
  Halo next;
  next.global_begin = g0;
  next.owned_begin = L;
  next.owned_count = n_owned;
  next.lower_count = n_lower;
  next.peers = peers;
  next.ghost_global.reserve(n_lower + n_upper);
  next.recv_begin.resize(n_peers);
  next.recv_count.resize(n_peers);
  ParticleStore q;
  q.resize(L + n_owned + n_upper);
  std::size_t lower_at = L - n_lower, upper_at = L + n_owned;
  for (std::size_t k = 0; k < n_peers; ++k) {
    std::size_t& at = peers[k] < me ? lower_at : upper_at;
    next.recv_begin[k] = at;
    next.recv_count[k] = ghosts[k].size();
    for (const GhostRecord& r : ghosts[k]) {
      store_record(q, at++, r);
      next.ghost_global.push_back(r.global);
    }
  }
  for (std::size_t k = 0; k < n_owned; ++k) copy_particle(p, ob + k, q, L + k);
  next.send_local.resize(n_peers);
  for (std::size_t k = 0; k < n_peers; ++k) {
    next.send_local[k] = send_owned[k];
    for (auto& x : next.send_local[k]) x += static_cast<std::uint32_t>(L);
  }

  // 7. Old entries to new ones: owned always, ghosts that are still ghosts.
  ParticleRenumbering r;
  r.new_index.assign(p.size(), ParticleRenumbering::kDropped);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::uint64_t g = halo.global_of(k);
    if (g == Halo::kNone) continue;
    const std::uint64_t to = next.local_of(g);
    if (to != Halo::kNone) r.new_index[k] = static_cast<std::uint32_t>(to);
  }

  // 8. Beams to the new local indices: every end is owned or a ghost by now.
  BeamStore& b = m.beams;
  for (std::size_t k = 0; k < ends.i.size(); ++k) {
    const std::uint64_t a = next.local_of(ends.i[k]), c = next.local_of(ends.j[k]);
    if (a == Halo::kNone || c == Halo::kNone)
      throw RunError("halo: beam " + std::to_string(ends.i[k]) + "–" + std::to_string(ends.j[k]) +
                     " has an end this rank holds no copy of");
    b.i[k] = static_cast<std::uint32_t>(a);
    b.j[k] = static_cast<std::uint32_t>(c);
  }
  p = std::move(q);
  halo = std::move(next);
  m.owned = {halo.owned_begin, halo.owned_end()};
  return r;
}

namespace {
/// One per-step round with every neighbour: `T` values per particle, `pack(out, i)` writing
/// owned particle i's and `unpack(in, i)` reading ghost i's, in the halo's send and receive order.
template <class T, std::size_t kPer, class Pack, class Unpack>
void refresh_ghosts(Comm& comm, Halo& halo, Pack pack, Unpack unpack) {
  const std::size_t np = halo.peers.size();
  halo.send_buffer.resize(np);
  halo.recv_buffer.resize(np);
  std::vector<std::span<const std::byte>> send(np);
  std::vector<std::span<std::byte>> recv(np);
  for (std::size_t k = 0; k < np; ++k) {
    const auto& ids = halo.send_local[k];
    halo.send_buffer[k].resize(ids.size() * kPer * sizeof(T));
    auto* out = reinterpret_cast<T*>(halo.send_buffer[k].data());
    for (std::size_t e = 0; e < ids.size(); ++e) pack(out + e * kPer, ids[e]);
    halo.recv_buffer[k].resize(halo.recv_count[k] * kPer * sizeof(T));
    send[k] = halo.send_buffer[k];
    recv[k] = halo.recv_buffer[k];
  }
  comm.exchange_sized(halo.peers, send, recv);
  for (std::size_t k = 0; k < np; ++k) {
    const auto* in = reinterpret_cast<const T*>(halo.recv_buffer[k].data());
    for (std::size_t e = 0; e < halo.recv_count[k]; ++e)
      unpack(in + e * kPer, halo.recv_begin[k] + e);
  }
}
}  // namespace

void refresh_ghost_state(Comm& comm, Halo& halo, ParticleStore& p) {
  double* a[kStateDoubles];
  for (std::size_t k = 0; k < kStateDoubles; ++k) a[k] = state_array(p, k)->data();
  refresh_ghosts<double, kStateDoubles>(
      comm, halo,
      [&](double* out, std::size_t i) {
        for (std::size_t k = 0; k < kStateDoubles; ++k) out[k] = a[k][i];
      },
      [&](const double* in, std::size_t i) {
        for (std::size_t k = 0; k < kStateDoubles; ++k) a[k][i] = in[k];
      });
}

void refresh_ghost_tags(Comm& comm, Halo& halo, ParticleStore& p) {
  refresh_ghosts<std::uint32_t, 1>(
      comm, halo, [&](std::uint32_t* out, std::size_t i) { *out = p.tag[i]; },
      [&](const std::uint32_t* in, std::size_t i) { p.tag[i] = *in; });
}

}  // namespace brisance::parallel
