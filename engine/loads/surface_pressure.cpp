#include "engine/loads/surface_pressure.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/common/error.h"

namespace brisance {

SurfacePressure::SurfacePressure(std::vector<PressurePatch> patches, const BeamStore* body)
    : body_(body), patches_(std::move(patches)) {
  std::size_t slots = 0;
  for (std::size_t k = 0; k < patches_.size(); ++k) {
    const PressurePatch& pp = patches_[k];
    const std::string field = "/load/patches/" + std::to_string(k);
    if (!pp.face.particles.empty() && !(pp.face.area_m2 > 0))
      throw InputError(field + "/area_m2",
                       "surface pressure: patch " + std::to_string(k) + " has particles but area " +
                           std::to_string(pp.face.area_m2) + " m²; allowed > 0");
    if (std::abs(norm(pp.face.outward_normal) - 1) > 1e-9)
      throw InputError(field + "/outward_normal", "surface pressure: the normal of patch " +
                                                      std::to_string(k) + " must be a unit vector");
    if (!(pp.t_off_s >= pp.t_on_s))
      throw InputError(field + "/t_off_s", "surface pressure: patch " + std::to_string(k) +
                                               " ends before it starts; allowed t_off >= t_on");
    first_slot_.push_back(slots);
    share_count_.push_back(pp.face.particles.size());
    slots += pp.face.particles.size();
  }
  closed_.assign(patches_.size(), 0);
  work_.resize(slots);
  for (const PressurePatch& pp : patches_) detached_.emplace_back(pp.face.particles.size(), 0);
}

std::size_t SurfacePressure::detached_count() const {
  std::size_t n = 0;
  for (const auto& d : detached_)
    for (unsigned char x : d) n += x;
  return n;
}

void SurfacePressure::release_detached(const ParticleStore& p) {
  bool suspect = false;
  for (std::size_t k = 0; k < patches_.size() && !suspect; ++k) {
    if (closed_[k]) continue;
    const auto& ids = patches_[k].face.particles;
    for (std::size_t j = 0; j < ids.size() && !suspect; ++j)
      suspect = !detached_[k][j] && (p.tag[ids[j]] & tag::lost_beam);
  }
  if (!suspect) return;
  has_intact_.assign(p.size(), 0);
  const BeamStore& b = *body_;
  for (std::size_t e = 0; e < b.size(); ++e)
    if (b.intact[e]) has_intact_[b.i[e]] = has_intact_[b.j[e]] = 1;
  for (std::size_t k = 0; k < patches_.size(); ++k) {
    const auto& ids = patches_[k].face.particles;
    for (std::size_t j = 0; j < ids.size(); ++j)
      if (!has_intact_[ids[j]]) detached_[k][j] = 1;
  }
}

void SurfacePressure::apply(double t_s, ParticleStore& p) {
  if (body_ && ++calls_since_check_ >= kRecheckCalls) {
    calls_since_check_ = 0;
    release_detached(p);
  }
  for (std::size_t k = 0; k < patches_.size(); ++k) {
    if (closed_[k]) continue;
    const PressurePatch& pp = patches_[k];
    const std::size_t n = pp.face.particles.size();
    if (n == 0) continue;
    const bool on = t_s >= pp.t_on_s && t_s < pp.t_off_s;
    const Vec3 f =
        on ? (-pp.pressure_Pa * pp.face.area_m2 / share_count_[k]) * pp.face.outward_normal : Vec3{};
    for (std::size_t j = 0; j < n; ++j) {
      const std::uint32_t i = pp.face.particles[j];
      const Vec3 fi = detached_[k][j] ? Vec3{} : f;
      work_.record(first_slot_[k] + j, fi, p.position(i));
      p.fx[i] += fi.x;
      p.fy[i] += fi.y;
      p.fz[i] += fi.z;
    }
    // One zero-force record after the window closes completes the trapezoid.
    if (t_s >= pp.t_off_s) closed_[k] = 1;
  }
}

void SurfacePressure::renumber(const ParticleRenumbering& r, const Model& m) {
  if (body_) body_ = &m.beams;
  std::vector<std::size_t> all_kept;
  std::size_t slots = 0;
  for (std::size_t k = 0; k < patches_.size(); ++k) {
    const std::vector<std::size_t> kept = r.apply(patches_[k].face.particles);
    keep_entries(detached_[k], kept);
    for (std::size_t x : kept) all_kept.push_back(first_slot_[k] + x);
    first_slot_[k] = slots;
    slots += kept.size();
  }
  work_.keep(all_kept);
}

SurfaceFace box_face(const ParticleStore& p, int axis, bool high, double depth_m) {
  if (axis < 0 || axis > 2) throw InputError("axis", "box_face: axis must be 0, 1 or 2");
  const std::vector<double>* c[3] = {&p.px, &p.py, &p.pz};
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], (*c[a])[i] - p.radius[i]);
      hi[a] = std::max(hi[a], (*c[a])[i] + p.radius[i]);
    }
  SurfaceFace f;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    const double x = (*c[axis])[i];
    const bool in =
        high ? x + p.radius[i] > hi[axis] - depth_m : x - p.radius[i] < lo[axis] + depth_m;
    if (in) f.particles.push_back(i);
  }
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  f.area_m2 = p.size() ? (hi[a1] - lo[a1]) * (hi[a2] - lo[a2]) : 0.0;
  Vec3 n;
  (axis == 0 ? n.x : axis == 1 ? n.y : n.z) = high ? 1.0 : -1.0;
  f.outward_normal = n;
  return f;
}

}  // namespace brisance

namespace brisance {

void SurfacePressure::save_state(StateWriter& out) const {
  out.put(static_cast<std::uint64_t>(detached_.size()));
  for (const auto& d : detached_) out.put(d);
  out.put(calls_since_check_);
  out.put(closed_);
  work_.save_state(out);
}

void SurfacePressure::restore_state(StateReader& in) {
  if (in.get<std::uint64_t>() != detached_.size())
    throw InputError("checkpoint", "surface pressure: the checkpoint has another patch count");
  for (auto& d : detached_) {
    const std::size_t n = d.size();
    in.get(d);
    if (d.size() != n)
      throw InputError("checkpoint", "surface pressure: the checkpoint has another face size");
  }
  in.get(calls_since_check_);
  in.get(closed_);
  work_.restore_state(in);
}

}  // namespace brisance
