#include "engine/api/fragment_table.h"

#include <cmath>
#include <numbers>

namespace brisance {

namespace {

std::string number(double v) { return nlohmann::json(v).dump(); }

}  // namespace

void FragmentTable::add(int replica, const analysis::FragmentLabels& labels, const ParticleStore& p,
                        double density_kg_m3) {
  const std::size_t first = size_.size(), n = labels.size.size();
  for (std::size_t f = 0; f < n; ++f) {
    replica_.push_back(static_cast<std::uint32_t>(replica));
    id_.push_back(static_cast<std::uint32_t>(f));
    size_.push_back(labels.size[f]);
  }
  for (auto* a : {&mass_kg_, &volume_m3_, &cx_, &cy_, &cz_, &vx_, &vy_, &vz_}) a->resize(first + n, 0.0);
  // Mass-weighted sums, particle by particle in index order (deterministic).
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t f = first + labels.fragment_of[i];
    const double r = p.radius[i];
    const double v = 4.0 / 3.0 * std::numbers::pi * r * r * r, m = density_kg_m3 * v;
    volume_m3_[f] += v;
    mass_kg_[f] += m;
    cx_[f] += m * p.px[i];
    cy_[f] += m * p.py[i];
    cz_[f] += m * p.pz[i];
    vx_[f] += m * p.vx[i];
    vy_[f] += m * p.vy[i];
    vz_[f] += m * p.vz[i];
  }
  for (std::size_t f = first; f < first + n; ++f) {
    const double m = mass_kg_[f];
    if (!(m > 0)) continue;
    for (auto* a : {&cx_, &cy_, &cz_, &vx_, &vy_, &vz_}) (*a)[f] /= m;
  }
}

std::string FragmentTable::csv() const {
  std::string out =
      "replica,fragment,size_particles,mass_kg,equivalent_diameter_mm,centroid_x_mm,centroid_y_mm,centroid_z_mm,"
      "velocity_x_m_s,velocity_y_m_s,velocity_z_m_s,speed_m_s\n";
  for (std::size_t f = 0; f < size_.size(); ++f) {
    const double d_mm = std::cbrt(6 * volume_m3_[f] / std::numbers::pi) * 1e3;
    const double speed = std::sqrt(vx_[f] * vx_[f] + vy_[f] * vy_[f] + vz_[f] * vz_[f]);
    out += std::to_string(replica_[f]) + "," + std::to_string(id_[f]) + "," + std::to_string(size_[f]) + "," +
           number(mass_kg_[f]) + "," + number(d_mm) + "," + number(cx_[f] * 1e3) + "," + number(cy_[f] * 1e3) +
           "," + number(cz_[f] * 1e3) + "," + number(vx_[f]) + "," + number(vy_[f]) + "," + number(vz_[f]) + "," +
           number(speed) + "\n";
  }
  return out;
}

nlohmann::json FragmentTable::to_json() const {
  return {{"replica", replica_}, {"id", id_}, {"size", size_}, {"mass_kg", mass_kg_}, {"volume_m3", volume_m3_},
          {"cx", cx_},           {"cy", cy_}, {"cz", cz_},     {"vx", vx_},           {"vy", vy_},
          {"vz", vz_}};
}

FragmentTable FragmentTable::from_json(const nlohmann::json& j) {
  FragmentTable t;
  j.at("replica").get_to(t.replica_);
  j.at("id").get_to(t.id_);
  j.at("size").get_to(t.size_);
  j.at("mass_kg").get_to(t.mass_kg_);
  j.at("volume_m3").get_to(t.volume_m3_);
  j.at("cx").get_to(t.cx_);
  j.at("cy").get_to(t.cy_);
  j.at("cz").get_to(t.cz_);
  j.at("vx").get_to(t.vx_);
  j.at("vy").get_to(t.vy_);
  j.at("vz").get_to(t.vz_);
  return t;
}

}  // namespace brisance
