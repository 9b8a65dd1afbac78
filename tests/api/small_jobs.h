#pragma once
// The shipped examples shrunk to seconds, shared by the api tests.
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace brisance::small_jobs {

inline nlohmann::json example(const std::string& name) {
  std::ifstream in(std::string(BRISANCE_SOURCE_DIR) + "/examples/" + name + ".json");
  return nlohmann::json::parse(in);
}

/// The lab cylinder shrunk: Ø30×30 mm, Ø6 mm hole, 2 mm FCC particles, 8 µs.
/// P_peak is lowered to 20 MPa: with a hole of one fifth of the diameter (the lab's is 1/14)
/// 85 MPa shatters nearly every beam of so small a cylinder, and the kernel's energy balance
/// then drifts past 10 % (measured 0.31 without, 0.36 with the quiet mantle; 0.04 at 20 MPa).
inline nlohmann::json small_blast() {
  nlohmann::json job = example("cylinder_blast");
  job["scene"]["diameter_mm"] = 30;
  job["scene"]["length_mm"] = 30;
  job["scene"]["hole_diameter_mm"] = 6;
  job["scene"]["particle_diameter_mm"] = 2;
  job["scene"]["packing"] = "fcc";
  job["load"]["stemming_mm"] = 5;
  job["load"]["P_peak_MPa"] = 20;
  job["run"]["t_end_us"] = 8;
  return job;
}

/// The shipped inflation or grinding example shrunk (Ø24×12 mm, 2 mm particles, 45 µs).
/// Quasi-statically the body force breaks beams once rho·a·R ≈ E·strain_threshold: a 12 mm
/// radius needs 3x the acceleration of the example's 35 mm, and 45 µs are short: rates 50x
/// (grinding at 1e11: 4 fragments at 30 µs, 79 at 45 µs, 359 at 60 µs).
inline nlohmann::json tiny_body_force(const char* kind) {
  nlohmann::json job = example(kind);
  job["scene"]["diameter_mm"] = 24;
  job["scene"]["length_mm"] = 12;
  job["scene"]["hole_diameter_mm"] = 4;
  job["scene"]["particle_diameter_mm"] = 2;
  job["analysis"]["fit"] = "none";
  for (const char* rate : {"inflation_rate_N_per_kg_s", "axial_rate_N_per_kg_s", "tangential_rate_N_per_kg_s"})
    if (job["load"].contains(rate)) job["load"][rate] = 1e11;
  job["run"]["t_end_us"] = 45;
  return job;
}

}  // namespace brisance::small_jobs
