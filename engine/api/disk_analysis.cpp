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

/// Radius where a per-bin fraction (bins of width d from Rh) first falls below 50 %,
/// interpolated between bin centres; Rh when the first bin with data is already below, R when
/// none is. Bins without data (NaN: no bond counted there) are skipped.
double half_crossing_radius(const std::vector<double>& f, double Rh, double d, double R) {
  int prev = -1;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (std::isnan(f[k])) continue;
    if (f[k] >= 0.5) {
      prev = static_cast<int>(k);
      continue;
    }
    if (prev < 0) return Rh;
    const double c0 = Rh + (prev + 0.5) * d, c1 = Rh + (k + 0.5) * d;
    return c0 + (f[prev] - 0.5) / (f[prev] - f[k]) * (c1 - c0);
  }
  return R;
}

}  // namespace

nlohmann::json DiskMeasures::to_json() const {
  nlohmann::json profile = nlohmann::json::array(), yielded = nlohmann::json::array();
  for (std::size_t k = 0; k < bin_outer_radius_m.size(); ++k)
    profile.push_back({bin_outer_radius_m[k] * 1e3, bin_broken_fraction[k]});
  for (std::size_t k = 0; k < bin_yielded_fraction.size(); ++k)
    if (!std::isnan(bin_yielded_fraction[k]))
      yielded.push_back({bin_outer_radius_m[k] * 1e3, bin_yielded_fraction[k]});
  auto compressive_json = [&]() -> nlohmann::json {
    if (compressive_crushed_zone_diameter_m < 0) return nullptr;
    return compressive_crushed_zone_diameter_m * 1e3;
  };
  return {{"radial_cracks_at_mantle", radial_cracks_at_mantle},
          {"ring_sectors", ring_sectors},
          {"cracked_sectors", cracked_sectors},
          {"saturated", saturated},
          {"crushed_zone_diameter_mm", crushed_zone_diameter_m * 1e3},
          {"broken_fraction_by_radius", profile},
          {"compressive_crushed_zone_diameter_mm", compressive_json()},
          {"compressive_strength_MPa", compressive_strength_Pa * 1e-6},
          {"yielded_fraction_by_radius", yielded}};
}

DiskMeasures measure_disk(const std::vector<double>& x0, const std::vector<double>& y0,
                          const std::vector<BeamEnds>& initial, const BeamStore& current,
                          const DiskGeometry& g, const std::vector<double>& min_strain,
                          double yield_strain) {
  DiskMeasures m;
  const std::vector<std::uint8_t> broken = broken_flags(initial, current);
  const double d = g.particle_diameter_m, R = g.radius_m, Rh = g.hole_radius_m;
  const double ring_from = R - 0.5 * d - d;
  const double two_pi = 2 * std::numbers::pi;
  m.ring_sectors = std::max(3, static_cast<int>(std::floor(two_pi * R / (2 * d))));
  std::vector<std::uint8_t> cracked(m.ring_sectors, 0);
  const int bins = std::max(1, static_cast<int>(std::ceil((R - Rh) / d)));
  std::vector<double> total(bins, 0), broke(bins, 0), radial(bins, 0), yielded(bins, 0);
  const bool compressive = !min_strain.empty() && min_strain.size() == initial.size() &&
                           yield_strain > 0;

  for (std::size_t k = 0; k < initial.size(); ++k) {
    const std::uint32_t a = initial[k].i, b = initial[k].j;
    const double mx = 0.5 * (x0[a] + x0[b]), my = 0.5 * (y0[a] + y0[b]);
    const double rho = std::hypot(mx, my);
    const int bin = std::clamp(static_cast<int>((rho - Rh) / d), 0, bins - 1);
    total[bin] += 1;
    broke[bin] += broken[k];
    if (compressive) {
      const double cx = x0[b] - x0[a], cy = y0[b] - y0[a];
      const double cos_radial = std::abs(cx * mx + cy * my) / (std::hypot(cx, cy) * rho);
      if (cos_radial >= std::sqrt(0.5)) {
        radial[bin] += 1;
        yielded[bin] += min_strain[k] <= -yield_strain;
      }
    }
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

  for (int k = 0; k < bins; ++k) {
    m.bin_outer_radius_m.push_back(Rh + (k + 1) * d);
    m.bin_broken_fraction.push_back(total[k] > 0 ? broke[k] / total[k] : 0.0);
  }
  m.crushed_zone_diameter_m = 2 * half_crossing_radius(m.bin_broken_fraction, Rh, d, R);
  if (compressive) {
    for (int k = 0; k < bins; ++k)
      m.bin_yielded_fraction.push_back(radial[k] > 0 ? yielded[k] / radial[k] : NAN);
    m.compressive_crushed_zone_diameter_m =
        2 * half_crossing_radius(m.bin_yielded_fraction, Rh, d, R);
  }
  return m;
}

BondCompressionRecorder::BondCompressionRecorder(const Model& model) {
  // The intact beams in store order: the order of beam_ends(), which the measure pairs them with.
  const BeamStore& b = model.beams;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (!b.intact[k]) continue;
    i_.push_back(b.i[k]);
    j_.push_back(b.j[k]);
    L0_.push_back(b.rest_length[k]);
  }
  min_strain_.assign(i_.size(), 0.0);
  opened_.assign(i_.size(), 0);
  open_strain_ = 2 * model.material.strain_threshold;
}

void BondCompressionRecorder::apply(double, ParticleStore& p) {
  for (std::size_t k = 0; k < i_.size(); ++k) {
    const std::uint32_t a = i_[k], b = j_[k];
    const double L = std::sqrt((p.px[b] - p.px[a]) * (p.px[b] - p.px[a]) +
                               (p.py[b] - p.py[a]) * (p.py[b] - p.py[a]) +
                               (p.pz[b] - p.pz[a]) * (p.pz[b] - p.pz[a]));
    const double strain = (L - L0_[k]) / L0_[k];
    // A bond opened past twice the fracture strain is broken: what presses its particles
    // together later is debris colliding, not the material's compression.
    if (strain > open_strain_) opened_[k] = 1;
    if (!opened_[k]) min_strain_[k] = std::min(min_strain_[k], strain);
  }
}

DiskRecorder::DiskRecorder(const nlohmann::json& scene, const Model& model,
                           double compressive_strength_Pa)
    : x0_(model.particles.px), y0_(model.particles.py), initial_(beam_ends(model.beams)),
      compressive_strength_Pa_(compressive_strength_Pa), E_Pa_(model.material.E_Pa) {
  geometry_.radius_m = 0.5e-3 * scene["diameter_mm"].get<double>();
  geometry_.hole_radius_m = 0.5e-3 * scene["hole_diameter_mm"].get<double>();
  geometry_.particle_diameter_m = 1e-3 * scene["particle_diameter_mm"].get<double>();
  if (compressive_strength_Pa_ > 0) pending_ = std::make_unique<BondCompressionRecorder>(model);
}

std::unique_ptr<Load> DiskRecorder::recorder() {
  recorder_ = pending_.get();
  return std::move(pending_);
}

nlohmann::json DiskRecorder::measure(const Model& model) const {
  DiskMeasures m = recorder_ ? measure_disk(x0_, y0_, initial_, model.beams, geometry_,
                                            recorder_->min_strain(),
                                            compressive_strength_Pa_ / E_Pa_)
                             : measure_disk(x0_, y0_, initial_, model.beams, geometry_);
  m.compressive_strength_Pa = compressive_strength_Pa_;
  return m.to_json();
}

}  // namespace brisance
