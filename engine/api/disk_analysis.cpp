#include "engine/api/disk_analysis.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace brisance {

namespace {

std::vector<std::uint8_t> broken_flags(const std::vector<BeamEnds>& initial, const BeamStore& current) {
  std::vector<std::uint64_t> intact;
  intact.reserve(current.size());
  for (std::size_t b = 0; b < current.size(); ++b) {
    if (!current.intact[b]) continue;
    const std::uint32_t a = std::min(current.i[b], current.j[b]), c = std::max(current.i[b], current.j[b]);
    intact.push_back((std::uint64_t{a} << 32) | c);
  }
  std::sort(intact.begin(), intact.end());
  std::vector<std::uint8_t> out(initial.size());
  for (std::size_t k = 0; k < initial.size(); ++k) {
    const std::uint32_t a = std::min(initial[k].i, initial[k].j), c = std::max(initial[k].i, initial[k].j);
    out[k] = !std::binary_search(intact.begin(), intact.end(), (std::uint64_t{a} << 32) | c);
  }
  return out;
}

}  // namespace

nlohmann::json DiskMeasures::to_json() const {
  nlohmann::json profile = nlohmann::json::array();
  for (std::size_t k = 0; k < bin_outer_radius_m.size(); ++k)
    profile.push_back({bin_outer_radius_m[k] * 1e3, bin_broken_fraction[k]});
  return {{"radial_cracks_at_mantle", radial_cracks_at_mantle},
          {"ring_sectors", ring_sectors},
          {"cracked_sectors", cracked_sectors},
          {"saturated", saturated},
          {"crushed_zone_diameter_mm", crushed_zone_diameter_m * 1e3},
          {"broken_fraction_by_radius", profile}};
}

DiskMeasures measure_disk(const std::vector<double>& x0, const std::vector<double>& y0,
                          const std::vector<BeamEnds>& initial, const BeamStore& current,
                          const DiskGeometry& g) {
  DiskMeasures m;
  const std::vector<std::uint8_t> broken = broken_flags(initial, current);
  const double d = g.particle_diameter_m, R = g.radius_m, Rh = g.hole_radius_m;
  const double ring_from = R - 0.5 * d - d;
  const double two_pi = 2 * std::numbers::pi;
  m.ring_sectors = std::max(3, static_cast<int>(std::floor(two_pi * R / (2 * d))));
  std::vector<std::uint8_t> cracked(m.ring_sectors, 0);
  const int bins = std::max(1, static_cast<int>(std::ceil((R - Rh) / d)));
  std::vector<double> total(bins, 0), broke(bins, 0);

  for (std::size_t k = 0; k < initial.size(); ++k) {
    const std::uint32_t a = initial[k].i, b = initial[k].j;
    const double mx = 0.5 * (x0[a] + x0[b]), my = 0.5 * (y0[a] + y0[b]);
    const double rho = std::hypot(mx, my);
    const int bin = std::clamp(static_cast<int>((rho - Rh) / d), 0, bins - 1);
    total[bin] += 1;
    broke[bin] += broken[k];
    if (!broken[k]) continue;
    if (std::hypot(x0[a], y0[a]) < ring_from || std::hypot(x0[b], y0[b]) < ring_from) continue;
    const double cx = x0[b] - x0[a], cy = y0[b] - y0[a];
    const double radial = std::abs(cx * mx + cy * my) / (std::hypot(cx, cy) * rho);
    if (radial >= std::sqrt(0.5)) continue;
    double phi = std::atan2(my, mx);
    if (phi < 0) phi += two_pi;
    cracked[std::min(m.ring_sectors - 1, static_cast<int>(phi / two_pi * m.ring_sectors))] = 1;
  }

  m.cracked_sectors = static_cast<int>(std::count(cracked.begin(), cracked.end(), 1));
  if (m.cracked_sectors == m.ring_sectors) {
    m.saturated = true;
    m.radial_cracks_at_mantle = m.ring_sectors / 2;
  } else {
    // Count run starts around the circle: a cracked sector whose predecessor is intact.
    for (int s = 0; s < m.ring_sectors; ++s)
      if (cracked[s] && !cracked[(s + m.ring_sectors - 1) % m.ring_sectors]) ++m.radial_cracks_at_mantle;
  }

  m.crushed_zone_diameter_m = 2 * Rh;
  bool found = false;
  for (int k = 0; k < bins; ++k) {
    const double f = total[k] > 0 ? broke[k] / total[k] : 0.0;
    m.bin_outer_radius_m.push_back(Rh + (k + 1) * d);
    m.bin_broken_fraction.push_back(f);
    if (found || f >= 0.5) continue;
    found = true;
    if (k > 0) {
      const double f0 = m.bin_broken_fraction[k - 1];
      const double c0 = Rh + (k - 0.5) * d, c1 = Rh + (k + 0.5) * d;
      m.crushed_zone_diameter_m = 2 * (c0 + (f0 - 0.5) / (f0 - f) * (c1 - c0));
    }
  }
  if (!found) m.crushed_zone_diameter_m = 2 * R;
  return m;
}

DiskRecorder::DiskRecorder(const nlohmann::json& scene, const Model& model)
    : x0_(model.particles.px), y0_(model.particles.py), initial_(beam_ends(model.beams)) {
  geometry_.radius_m = 0.5e-3 * scene["diameter_mm"].get<double>();
  geometry_.hole_radius_m = 0.5e-3 * scene["hole_diameter_mm"].get<double>();
  geometry_.particle_diameter_m = 1e-3 * scene["particle_diameter_mm"].get<double>();
}

}  // namespace brisance
