#include "engine/scene/surface_tags.h"

namespace brisance {

std::size_t tag_free_surface(Model& model, const Domain& domain, double d_max_m) {
  ParticleStore& p = model.particles;
  const std::size_t n = p.size();
  std::vector<std::uint32_t> beams_of(n, 0);
  for (std::size_t b = 0; b < model.beams.size(); ++b) {
    ++beams_of[model.beams.i[b]];
    ++beams_of[model.beams.j[b]];
  }
  std::vector<std::uint8_t> near_boundary(n);
  double interior_beams = 0;
  std::size_t interior = 0;
  for (std::size_t k = 0; k < n; ++k) {
    near_boundary[k] = domain.depth(p.position(k)) < d_max_m;
    if (!near_boundary[k]) {
      interior_beams += beams_of[k];
      ++interior;
    }
  }
  const double threshold =
      interior > 0 ? 0.5 * interior_beams / static_cast<double>(interior) : 0.0;
  std::size_t tagged = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (near_boundary[k] || beams_of[k] < threshold) {
      p.tag[k] |= tag::free_surface;
      ++tagged;
    }
  }
  return tagged;
}

}  // namespace brisance
