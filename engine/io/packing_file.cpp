#include "engine/io/packing_file.h"

#include <array>
#include <cstring>
#include <fstream>

#include "engine/common/error.h"
#include "engine/common/utc_time.h"
#include "engine/io/framed_file.h"
#include "engine/kernel/state_io.h"

namespace brisance {

namespace {

constexpr FrameKind kPackingFrame{"BRISANCE-PACK\n", kPackingFormat, "packing file",
                                  "make it again with `brisance pack`"};

template <class Store>
auto particle_arrays(Store& p) {
  return std::array{&p.px, &p.py, &p.pz, &p.radius};
}
template <class Store>
auto beam_arrays(Store& b) {
  return std::array{&b.rest_length, &b.ax, &b.ay, &b.az};
}

nlohmann::json units_record() {
  return {{"length", "m"},
          {"arrays", "px, py, pz, radius, rest_length in m; ax, ay, az unit vectors"},
          {"frame", "box: [0, size] on each axis; cylinder and disk: axis on z through x = y = 0, "
                    "z in [0, length]"}};
}

PackingContents parse(const char* data, std::size_t size) {
  PackingContents c;
  StateReader r(data, size);
  std::vector<std::uint8_t> cbor;
  r.get(cbor);
  try {
    c.record = nlohmann::json::from_cbor(cbor);
  } catch (const nlohmann::json::exception&) {
    throw InputError("packing", "its record does not parse");
  }
  ParticleStore& p = c.particles;
  std::vector<double> px, py, pz, radius;
  for (auto* a : {&px, &py, &pz, &radius}) r.get(*a);
  std::vector<std::uint32_t> tags;
  std::vector<std::uint16_t> regions;
  r.get(tags);
  r.get(regions);
  BeamStore& b = c.beams;
  r.get(b.i);
  r.get(b.j);
  for (auto* a : beam_arrays(b)) r.get(*a);
  r.expect_end();

  const std::size_t n = px.size(), m = b.i.size();
  bool ok = py.size() == n && pz.size() == n && radius.size() == n && tags.size() == n &&
            regions.size() == n && b.j.size() == m;
  for (const auto* a : beam_arrays(b)) ok = ok && a->size() == m;
  if (!ok) throw InputError("packing", "its particle or beam arrays disagree in length");
  const auto recorded = [&](const char* key) {
    return c.record.contains(key) && c.record[key].is_number_unsigned() ? c.record[key].get<std::uint64_t>()
                                                                         : ~std::uint64_t{0};
  };
  if (recorded("particles") != n || recorded("beams") != m)
    throw InputError("packing", "it holds " + std::to_string(n) + " particles and " + std::to_string(m) +
                                    " beams, not the counts its record states");
  for (std::size_t k = 0; k < m; ++k)
    if (!(b.i[k] < b.j[k] && b.j[k] < n))
      throw InputError("packing", "beam " + std::to_string(k) + " joins particles " + std::to_string(b.i[k]) +
                                      " and " + std::to_string(b.j[k]) + " of " + std::to_string(n));
  p.resize(n);
  p.px = std::move(px);
  p.py = std::move(py);
  p.pz = std::move(pz);
  p.radius = std::move(radius);
  p.tag = std::move(tags);
  p.region = std::move(regions);
  b.stiffness_factor.assign(m, 1.0f);
  b.intact.assign(m, 1);
  return c;
}

}  // namespace

void write_packing(const std::filesystem::path& path, nlohmann::json record, const ParticleStore& p,
                   const BeamStore& b) {
  for (std::size_t k = 0; k < b.size(); ++k)
    if (!b.intact[k] || b.stiffness_factor[k] != 1.0f)
      throw InputError(path.string(), "beam " + std::to_string(k) +
                                          " is broken or weak: a packing holds the geometry before a "
                                          "material is applied");
  record["units"] = units_record();
  record["created_utc"] = utc_timestamp();
  record["particles"] = p.size();
  record["beams"] = b.size();
  FramedWriter out(path, kPackingFrame);
  const std::vector<std::uint8_t> cbor = nlohmann::json::to_cbor(record);
  out.part([&](StateWriter& w) { w.put(cbor); });
  for (const auto* a : particle_arrays(p)) out.part([&](StateWriter& w) { w.put(*a); });
  out.part([&](StateWriter& w) {
    w.put(p.tag);
    w.put(p.region);
  });
  out.part([&](StateWriter& w) {
    w.put(b.i);
    w.put(b.j);
  });
  for (const auto* a : beam_arrays(b)) out.part([&](StateWriter& w) { w.put(*a); });
  out.commit();
}

PackingContents read_packing(const std::filesystem::path& path) {
  const FramedPayload framed =
      read_framed(path, kPackingFrame, "no such file (make one with `brisance pack JOB --out FILE`)");
  try {
    return parse(framed.data(), framed.size);
  } catch (const InputError& e) {
    // StateReader's own words speak of checkpoints.
    const std::string why = e.pointer() == "packing" ? e.what() : "its payload is cut or of another layout";
    throw InputError(path.string(), "not a usable packing file: " + why);
  }
}

bool looks_like_packing_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof head);
  return in.gcount() == sizeof head && std::memcmp(head, kPackingFrame.magic, std::strlen(kPackingFrame.magic)) == 0;
}

}  // namespace brisance
