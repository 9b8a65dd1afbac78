#include "engine/loads/point_force.h"

namespace brisance {

PointForces::PointForces(std::vector<std::uint32_t> particles,
                         std::function<Vec3(double, std::size_t)> force_N)
    : particles_(std::move(particles)), force_N_(std::move(force_N)) {
  last_force_.resize(particles_.size());
  last_position_.resize(particles_.size());
}

void PointForces::apply(double t_s, ParticleStore& p) {
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const std::uint32_t i = particles_[k];
    const Vec3 f = force_N_(t_s, k);
    const Vec3 x = p.position(i);
    if (!first_) work_J_ += dot(0.5 * (f + last_force_[k]), x - last_position_[k]);
    last_force_[k] = f;
    last_position_[k] = x;
    p.fx[i] += f.x;
    p.fy[i] += f.y;
    p.fz[i] += f.z;
  }
  first_ = false;
}

}  // namespace brisance

namespace brisance {

void PointForces::save_state(StateWriter& out) const {
  out.put(last_force_);
  out.put(last_position_);
  out.put(first_);
  out.put(work_J_);
}

void PointForces::restore_state(StateReader& in) {
  in.get(last_force_);
  in.get(last_position_);
  in.get(first_);
  in.get(work_J_);
}

}  // namespace brisance
