#include "engine/io/checkpoint.h"

#include <array>

#include "engine/common/error.h"
#include "engine/io/framed_file.h"
#include "engine/kernel/state_io.h"

namespace brisance {

namespace {

constexpr FrameKind kCheckpointFrame{"BRISANCE-CKPT\n", kCheckpointFormat, "checkpoint",
                                     "it cannot be resumed"};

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

CheckpointContents parse_payload(const char* payload, std::size_t payload_bytes);

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const nlohmann::json& run,
                      const Model& model, const SimulationState& simulation) {
  FramedWriter out(path, kCheckpointFrame);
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

  out.commit();
}

CheckpointContents read_checkpoint(const std::filesystem::path& path) {
  const std::string where = path.string();
  const FramedPayload framed = read_framed(
      path, kCheckpointFrame, "no checkpoint here (the run wrote none, or it finished and removed it)");
  try {
    return parse_payload(framed.data(), framed.size);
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
