#include "engine/parallel/decompose.h"

#include <cstring>

#include "engine/kernel/parallel.h"
#include "engine/parallel/bytes.h"

namespace brisance::parallel {

namespace {

/// One particle as gathered to rank 0: every array of ParticleStore.
struct ParticleRow {
  double d[kParticleDoubles];  // px py pz vx vy vz qw qx qy qz wx wy wz fx fy fz tx ty tz inv_mass
                               // inv_inertia radius
  std::uint32_t tag;
  std::uint16_t region;
};

/// One beam as gathered: its ends in global ids and its arrays.
struct BeamRow {
  std::uint64_t i, j;
  double rest_length, ax, ay, az;
  float stiffness_factor;
  std::uint8_t intact;
};

void copy_beam(const BeamStore& from, std::size_t k, BeamStore& to) {
  to.i.push_back(from.i[k]);
  to.j.push_back(from.j[k]);
  to.rest_length.push_back(from.rest_length[k]);
  to.ax.push_back(from.ax[k]);
  to.ay.push_back(from.ay[k]);
  to.az.push_back(from.az[k]);
  to.stiffness_factor.push_back(from.stiffness_factor[k]);
  to.intact.push_back(from.intact[k]);
}

}  // namespace

RankModel decompose(Comm& comm, const Model& whole, const HaloSettings& settings) {
  const Partition part = partition_blocks(whole.particles.size(), comm.size(), kBlock);
  const std::uint64_t g0 = part.begin(comm.rank()), g1 = part.end(comm.rank());
  const std::size_t n = g1 - g0;

  RankModel out;
  Model& m = out.model;
  m.section = whole.section;
  m.material = whole.material;
  m.particles.resize(n);
  for (std::size_t k = 0; k < n; ++k) copy_particle(whole.particles, g0 + k, m.particles, k);
  // Every beam with an owned end, in the global order (so the local store stays sorted by ends).
  GlobalBeamEnds ends;
  const BeamStore& b = whole.beams;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const bool owned_i = b.i[k] >= g0 && b.i[k] < g1, owned_j = b.j[k] >= g0 && b.j[k] < g1;
    if (!owned_i && !owned_j) continue;
    copy_beam(b, k, m.beams);
    ends.i.push_back(b.i[k]);
    ends.j.push_back(b.j[k]);
  }
  Halo halo;
  halo.global_begin = g0;
  halo.owned_begin = 0;
  halo.owned_count = n;
  m.owned = {0, n};
  const ParticleRenumbering pre_to_local = build_halo(comm, part, halo, m, ends, settings.width_m);

  out.global_to_local.new_index.assign(whole.particles.size(), ParticleRenumbering::kDropped);
  for (std::size_t k = 0; k < n; ++k)
    out.global_to_local.new_index[g0 + k] = pre_to_local.new_index[k];
  out.exchange = std::make_unique<MpiRankExchange>(comm, part, std::move(halo), settings);
  return out;
}

Model gather_model(Comm& comm, const Model& local, const Halo& halo, std::uint64_t* bytes) {
  const ParticleStore& p = local.particles;
  std::vector<ParticleRow> rows(halo.owned_count);
  for (std::size_t k = 0; k < halo.owned_count; ++k) {
    const std::size_t i = halo.owned_begin + k;
    ParticleRow& r = rows[k];
    r = ParticleRow{};
    for (int a = 0; a < kParticleDoubles; ++a) r.d[a] = (p.*kParticleDoubleArrays[a])[i];
    r.tag = p.tag[i];
    r.region = p.region[i];
  }
  const BeamStore& b = local.beams;
  std::vector<BeamRow> beams;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (!local.owns(b.i[k])) continue;  // the beams of this rank's owner blocks
    BeamRow r{};
    r.i = halo.global_of(b.i[k]);
    r.j = halo.global_of(b.j[k]);
    r.rest_length = b.rest_length[k];
    r.ax = b.ax[k];
    r.ay = b.ay[k];
    r.az = b.az[k];
    r.stiffness_factor = b.stiffness_factor[k];
    r.intact = b.intact[k];
    beams.push_back(r);
  }
  const std::vector<std::byte> all_rows = comm.gather_to_root(to_bytes(rows));
  const std::vector<std::byte> all_beams = comm.gather_to_root(to_bytes(beams));
  Model whole;
  if (comm.rank() != 0) return whole;
  if (bytes) *bytes = all_rows.size() + all_beams.size();
  whole.section = local.section;
  whole.material = local.material;
  const std::size_t n = all_rows.size() / sizeof(ParticleRow);
  whole.particles.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    ParticleRow r;
    std::memcpy(&r, all_rows.data() + k * sizeof(ParticleRow), sizeof r);
    for (int a = 0; a < kParticleDoubles; ++a)
      (whole.particles.*kParticleDoubleArrays[a])[k] = r.d[a];
    whole.particles.tag[k] = r.tag;
    whole.particles.region[k] = r.region;
  }
  const std::size_t nb = all_beams.size() / sizeof(BeamRow);
  BeamStore& wb = whole.beams;
  for (std::size_t k = 0; k < nb; ++k) {
    BeamRow r;
    std::memcpy(&r, all_beams.data() + k * sizeof(BeamRow), sizeof r);
    wb.i.push_back(static_cast<std::uint32_t>(r.i));
    wb.j.push_back(static_cast<std::uint32_t>(r.j));
    wb.rest_length.push_back(r.rest_length);
    wb.ax.push_back(r.ax);
    wb.ay.push_back(r.ay);
    wb.az.push_back(r.az);
    wb.stiffness_factor.push_back(r.stiffness_factor);
    wb.intact.push_back(r.intact);
  }
  return whole;
}

}  // namespace brisance::parallel
