#include "engine/io/checkpoint.h"

#include <zlib.h>

#include <array>
#include <cstring>
#include <fstream>

#include "engine/common/error.h"
#include "engine/common/version.h"
#include "engine/io/atomic_file.h"
#include "engine/kernel/state_io.h"

namespace brisance {

namespace {

constexpr char kMagic[16] = "BRISANCE-CKPT\n";
constexpr std::uint32_t kByteOrder = 0x01020304;
constexpr std::size_t kWriterBytes = 40;
constexpr std::size_t kHeaderBytes = 16 + 4 + 4 + kWriterBytes;
constexpr char kEnd[4] = {'E', 'N', 'D', '\0'};
constexpr std::size_t kTrailerBytes = 8 + 4 + 4;

/// The particle arrays in file order (every array, constants included: a resumed run does not
/// depend on the scene builder reproducing them).
template <class Store>
auto particle_doubles(Store& p) {
  return std::array{&p.px, &p.py, &p.pz, &p.vx, &p.vy, &p.vz, &p.qw, &p.qx, &p.qy, &p.qz,
                    &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz,
                    &p.inv_mass, &p.inv_inertia, &p.radius};
}
template <class Store>
auto beam_doubles(Store& b) {
  return std::array{&b.rest_length, &b.ax, &b.ay, &b.az};
}

/// Writes the payload to the file one part at a time, keeping its CRC and size.
class PayloadOut {
 public:
  explicit PayloadOut(AtomicFile& f) : f_(f) {}
  template <class Fill>
  void part(Fill fill) {
    buffer_.clear();
    StateWriter w(buffer_);
    fill(w);
    crc_ = crc32_z(crc_, reinterpret_cast<const Bytef*>(buffer_.data()), buffer_.size());
    bytes_ += buffer_.size();
    f_.write(buffer_);
  }
  std::uint64_t bytes() const { return bytes_; }
  std::uint32_t crc() const { return static_cast<std::uint32_t>(crc_); }

 private:
  AtomicFile& f_;
  std::string buffer_;
  uLong crc_ = crc32_z(0, nullptr, 0);
  std::uint64_t bytes_ = 0;
};

void put_simulation(StateWriter& w, const SimulationState& s) {
  SimulationState::fields(s, [&](const auto& x) { w.put(x); });
  Contacts::ListState::fields(s.contacts, [&](const auto& x) { w.put(x); });
  w.put(s.loads);
}

void get_simulation(StateReader& r, SimulationState& s) {
  SimulationState::fields(s, [&](auto& x) { r.get(x); });
  Contacts::ListState::fields(s.contacts, [&](auto& x) { r.get(x); });
  r.get(s.loads);
}

std::string writer_text() {
  return std::string(version()) + " git " + git_commit();
}

CheckpointContents parse_payload(const char* payload, std::size_t payload_bytes);

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const nlohmann::json& run,
                      const Model& model, const SimulationState& simulation) {
  AtomicFile f(path);
  char header[kHeaderBytes] = {};
  std::memcpy(header, kMagic, 16);
  std::memcpy(header + 16, &kCheckpointFormat, 4);
  std::memcpy(header + 20, &kByteOrder, 4);
  const std::string writer = writer_text();
  std::memcpy(header + 24, writer.data(), std::min(writer.size(), kWriterBytes - 1));
  f.write(header, sizeof header);

  PayloadOut out(f);
  const std::vector<std::uint8_t> cbor = nlohmann::json::to_cbor(run);
  out.part([&](StateWriter& w) { w.put(cbor); });
  const ParticleStore& p = model.particles;
  for (const auto* a : particle_doubles(p)) out.part([&](StateWriter& w) { w.put(*a); });
  out.part([&](StateWriter& w) {
    w.put(p.tag);
    w.put(p.region);
  });
  const BeamStore& b = model.beams;
  out.part([&](StateWriter& w) {
    w.put(b.i);
    w.put(b.j);
  });
  for (const auto* a : beam_doubles(b)) out.part([&](StateWriter& w) { w.put(*a); });
  out.part([&](StateWriter& w) {
    w.put(b.stiffness_factor);
    w.put(b.intact);
  });
  out.part([&](StateWriter& w) { put_simulation(w, simulation); });

  char trailer[kTrailerBytes];
  const std::uint64_t bytes = out.bytes();
  const std::uint32_t crc = out.crc();
  std::memcpy(trailer, &bytes, 8);
  std::memcpy(trailer + 8, &crc, 4);
  std::memcpy(trailer + 12, kEnd, 4);
  f.write(trailer, sizeof trailer);
  f.commit();
}

CheckpointContents read_checkpoint(const std::filesystem::path& path) {
  const std::string where = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(where, "no checkpoint here (the run wrote none, or it finished and removed it)");
  std::ifstream in(path, std::ios::binary);
  std::string data(std::filesystem::file_size(path, ec), '\0');
  if (ec || !in.read(data.data(), static_cast<std::streamsize>(data.size())))
    throw InputError(where, "cannot read the checkpoint");

  if (data.size() < 16 || std::memcmp(data.data(), kMagic, 16) != 0)
    throw InputError(where, "not a brisance checkpoint");
  if (data.size() < kHeaderBytes + kTrailerBytes)
    throw InputError(where, "the checkpoint is cut short (" + std::to_string(data.size()) +
                                " bytes); it cannot be resumed");
  std::uint32_t format = 0, order = 0;
  std::memcpy(&format, data.data() + 16, 4);
  std::memcpy(&order, data.data() + 20, 4);
  const std::string writer(data.data() + 24, strnlen(data.data() + 24, kWriterBytes));
  if (order != kByteOrder)
    throw InputError(where, "the checkpoint was written on a machine of the other byte order");
  if (format != kCheckpointFormat)
    throw InputError(where, "checkpoint format " + std::to_string(format) + " (written by brisance " +
                                writer + "); this build (" + writer_text() + ") reads format " +
                                std::to_string(kCheckpointFormat) +
                                " only: resume it with the version that wrote it");
  const char* tail = data.data() + data.size() - kTrailerBytes;
  std::uint64_t bytes = 0;
  std::uint32_t crc = 0;
  std::memcpy(&bytes, tail, 8);
  std::memcpy(&crc, tail + 8, 4);
  const std::size_t payload_bytes = data.size() - kHeaderBytes - kTrailerBytes;
  if (std::memcmp(tail + 12, kEnd, 4) != 0 || bytes != payload_bytes)
    throw InputError(where, "the checkpoint is cut short or padded (" + std::to_string(data.size()) +
                                " bytes); it cannot be resumed");
  const char* payload = data.data() + kHeaderBytes;
  if (crc32_z(crc32_z(0, nullptr, 0), reinterpret_cast<const Bytef*>(payload), payload_bytes) != crc)
    throw InputError(where, "the checkpoint is damaged (its CRC-32 does not match); it cannot be resumed");

  try {
    return parse_payload(payload, payload_bytes);
  } catch (const InputError& e) {
    throw InputError(where, e.what());
  }
}

namespace {
CheckpointContents parse_payload(const char* payload, std::size_t payload_bytes) {
  CheckpointContents c;
  StateReader r(payload, payload_bytes);
  std::vector<std::uint8_t> cbor;
  r.get(cbor);
  try {
    c.run = nlohmann::json::from_cbor(cbor);
  } catch (const nlohmann::json::exception&) {
    throw InputError("checkpoint", "the checkpoint's run record does not parse");
  }
  ParticleStore& p = c.particles;
  for (auto* a : particle_doubles(p)) r.get(*a);
  r.get(p.tag);
  r.get(p.region);
  BeamStore& b = c.beams;
  r.get(b.i);
  r.get(b.j);
  for (auto* a : beam_doubles(b)) r.get(*a);
  r.get(b.stiffness_factor);
  r.get(b.intact);
  get_simulation(r, c.simulation);
  r.expect_end();
  const std::size_t n = p.size(), m = b.size();
  bool sizes_ok = p.tag.size() == n && p.region.size() == n && b.j.size() == m &&
                  b.stiffness_factor.size() == m && b.intact.size() == m;
  for (const auto* a : particle_doubles(p)) sizes_ok = sizes_ok && a->size() == n;
  for (const auto* a : beam_doubles(b)) sizes_ok = sizes_ok && a->size() == m;
  if (!sizes_ok) throw InputError("checkpoint", "the particle or beam arrays disagree in length");
  return c;
}
}  // namespace

}  // namespace brisance
