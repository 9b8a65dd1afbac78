#include "engine/api/bands.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/common/error.h"

namespace brisance {

std::vector<double> axial_distances_m(const ParticleStore& p, double axis_x_m, double axis_y_m) {
  std::vector<double> d(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) d[i] = std::hypot(p.px[i] - axis_x_m, p.py[i] - axis_y_m);
  return d;
}

BandAccumulator::BandAccumulator(double inner_mm, std::vector<double> edges_mm, double outer_mm,
                                 std::uint64_t small_max_particles)
    : small_max_(small_max_particles) {
  radii_mm_.push_back(inner_mm);
  double prev = inner_mm;
  for (std::size_t k = 0; k < edges_mm.size(); ++k) {
    const double e = edges_mm[k];
    if (!(std::isfinite(e) && e > prev && e < outer_mm)) {
      std::ostringstream m;
      m << "analysis.bands_mm[" << k << "] = " << e << " is out of range; band radii must increase "
        << "strictly and lie between the hole radius " << inner_mm << " mm and the cylinder radius "
        << outer_mm << " mm";
      throw InputError("/analysis/bands_mm/" + std::to_string(k), m.str());
    }
    radii_mm_.push_back(e);
    prev = e;
  }
  radii_mm_.push_back(outer_mm);
  const std::size_t n = radii_mm_.size() - 1;
  mass_kg_.assign(n, 0.0);
  single_kg_.assign(n, 0.0);
  small_kg_.assign(n, 0.0);
  particles_.assign(n, 0);
}

std::size_t BandAccumulator::band_of(double distance_m) const {
  const double r_mm = distance_m * 1e3;
  // First interior edge strictly above r: a particle exactly on an edge belongs to the outer band.
  const auto it = std::upper_bound(radii_mm_.begin() + 1, radii_mm_.end() - 1, r_mm);
  return static_cast<std::size_t>(it - (radii_mm_.begin() + 1));
}

void BandAccumulator::add(const std::vector<double>& distance0_m, const std::vector<double>& mass_kg,
                          const std::vector<std::uint32_t>& fragment_of,
                          const std::vector<std::uint64_t>& fragment_size) {
  if (distance0_m.size() != mass_kg.size() || distance0_m.size() != fragment_of.size())
    throw InputError("/analysis/bands_mm", "band analysis: " + std::to_string(distance0_m.size()) +
                                               " distances, " + std::to_string(mass_kg.size()) +
                                               " masses and " + std::to_string(fragment_of.size()) +
                                               " fragment ids; they must agree");
  for (std::size_t i = 0; i < distance0_m.size(); ++i) {
    const std::uint32_t f = fragment_of[i];
    if (f >= fragment_size.size())
      throw InputError("/analysis/bands_mm", "band analysis: particle " + std::to_string(i) +
                                                 " has fragment id " + std::to_string(f) +
                                                 ", beyond the " +
                                                 std::to_string(fragment_size.size()) + " fragments");
    const std::size_t b = band_of(distance0_m[i]);
    const double m = mass_kg[i];
    mass_kg_[b] += m;
    ++particles_[b];
    if (fragment_size[f] == 1) single_kg_[b] += m;
    if (fragment_size[f] <= small_max_) small_kg_[b] += m;
  }
}

nlohmann::json BandAccumulator::sums() const {
  return {{"mass_kg", mass_kg_}, {"single_kg", single_kg_}, {"small_kg", small_kg_},
          {"particles", particles_}};
}

void BandAccumulator::restore_sums(const nlohmann::json& j) {
  const std::size_t n = mass_kg_.size();
  mass_kg_ = j.at("mass_kg").get<std::vector<double>>();
  single_kg_ = j.at("single_kg").get<std::vector<double>>();
  small_kg_ = j.at("small_kg").get<std::vector<double>>();
  particles_ = j.at("particles").get<std::vector<std::uint64_t>>();
  if (mass_kg_.size() != n || single_kg_.size() != n || small_kg_.size() != n || particles_.size() != n)
    throw InputError("checkpoint", "the band sums in the checkpoint have another band count");
}

nlohmann::json BandAccumulator::to_json() const {
  using json = nlohmann::json;
  auto ratio = [](double a, double b) -> json { return b > 0 ? json(a / b) : json(nullptr); };
  double single_total = 0;
  for (double v : single_kg_) single_total += v;
  json layers = json::array();
  for (std::size_t b = 0; b < mass_kg_.size(); ++b)
    layers.push_back({{"r_inner_mm", radii_mm_[b]},
                      {"r_outer_mm", radii_mm_[b + 1]},
                      {"particles", particles_[b]},
                      {"mass_kg", mass_kg_[b]},
                      {"single_particle_mass_kg", single_kg_[b]},
                      {"small_fragment_mass_kg", small_kg_[b]},
                      {"single_particle_fraction", ratio(single_kg_[b], mass_kg_[b])},
                      {"small_fragment_fraction", ratio(small_kg_[b], mass_kg_[b])},
                      {"single_particle_share", ratio(single_kg_[b], single_total)}});
  json edges = json::array();
  for (std::size_t k = 1; k + 1 < radii_mm_.size(); ++k) edges.push_back(radii_mm_[k]);
  return {{"membership", "initial distance of each particle from the cylinder axis"},
          {"edges_mm", edges},
          {"small_fragment_max_particles", small_max_},
          {"single_particle_mass_kg", single_total},
          {"outer_to_inner_single_particle_mass", ratio(single_kg_.back(), single_kg_.front())},
          {"layers", layers}};
}

std::optional<BandAccumulator> bands_for_job(const nlohmann::json& job) {
  const nlohmann::json& scene = job["scene"];
  if (scene["kind"] != "cylinder") return std::nullopt;
  const double inner_mm = 0.5 * scene["hole_diameter_mm"].get<double>();
  const double outer_mm = 0.5 * scene["diameter_mm"].get<double>();
  std::vector<double> edges;
  if (job["analysis"].contains("bands_mm")) {
    for (const auto& e : job["analysis"]["bands_mm"]) edges.push_back(e.get<double>());
  } else {
    // The thesis's bands, as far as they fit: a default must not refuse a smaller cylinder.
    for (double e : kDefaultBandEdges_mm)
      if (e > inner_mm && e < outer_mm) edges.push_back(e);
  }
  return BandAccumulator(inner_mm, std::move(edges), outer_mm);
}

void add_packing(BandAccumulator& bands, const std::vector<double>& distance0_m,
                 const ParticleStore& p, const analysis::FragmentLabels& labels) {
  std::vector<double> mass(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) mass[i] = p.mass(i);
  bands.add(distance0_m, mass, labels.fragment_of, labels.size);
}

}  // namespace brisance
