#include "engine/scene/scene_spec.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "engine/common/error.h"

namespace brisance {

namespace {

constexpr double kMm = 1e-3;

std::string pointer(const std::string& key) { return "/scene/" + key; }

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

const nlohmann::json& field(const nlohmann::json& scene, const std::string& key) {
  const auto it = scene.find(key);
  if (it == scene.end()) throw InputError(pointer(key), "scene." + key + " is missing");
  return *it;
}

double number(const nlohmann::json& scene, const std::string& key) {
  const auto& v = field(scene, key);
  if (!v.is_number()) throw InputError(pointer(key), "scene." + key + " must be a number");
  return v.get<double>();
}

std::string text(const nlohmann::json& scene, const std::string& key) {
  const auto& v = field(scene, key);
  if (!v.is_string()) throw InputError(pointer(key), "scene." + key + " must be a string");
  return v.get<std::string>();
}

/// Checks lo < v <= hi (open_lo) or lo <= v <= hi; NaN fails both.
void check_range(const std::string& key, double v, double lo, double hi, bool open_lo,
                 const std::string& unit) {
  const bool ok = (open_lo ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    throw InputError(pointer(key), "scene." + key + " = " + fmt(v) + unit +
                                       " is out of range; allowed " + fmt(lo) +
                                       (open_lo ? " < " : " <= ") + key + " <= " + fmt(hi) + unit);
  }
}

/// Cylinder and disk: the coaxial hole must fit inside the diameter (both mm).
void check_hole(double hole, double diameter) {
  if (!(hole >= 0.0 && hole < diameter)) {
    throw InputError(pointer("hole_diameter_mm"),
                     "scene.hole_diameter_mm = " + fmt(hole) +
                         " mm is out of range; allowed 0 <= hole_diameter_mm < diameter_mm = " +
                         fmt(diameter) + " mm");
  }
}

}  // namespace

double SceneSpec::d_min_m() const {
  return bidisperse() ? std::min(diameter_m, diameter_2_m) : diameter_m;
}
double SceneSpec::d_max_m() const {
  return bidisperse() ? std::max(diameter_m, diameter_2_m) : diameter_m;
}

double SceneSpec::mean_particle_volume_m3() const {
  const auto v = [](double d) { return std::numbers::pi * d * d * d / 6.0; };
  if (!bidisperse()) return v(diameter_m);
  return (1.0 - fraction_2) * v(diameter_m) + fraction_2 * v(diameter_2_m);
}

SceneSpec parse_scene(const nlohmann::json& scene) {
  if (!scene.is_object()) throw InputError("/scene", "scene must be an object");
  SceneSpec s;
  const std::string kind = text(scene, "kind");
  if (kind == "box" || kind == "crack_cube") {
    s.domain.kind = ShapeKind::box;
    // The one place a single edge (DESIGN §7: "size_mm": 3.0, a cube) becomes [x, y, z].
    const auto& given = field(scene, "size_mm");
    if (given.is_number()) check_range("size_mm", given.get<double>(), 0.0, 1e4, true, " mm");
    const nlohmann::json size = given.is_number() ? nlohmann::json{given, given, given} : given;
    if (!size.is_array() || size.size() != 3 ||
        !std::all_of(size.begin(), size.end(), [](const auto& v) { return v.is_number(); }))
      throw InputError(pointer("size_mm"),
                       "scene.size_mm must be a number (cube edge) or an array of 3 numbers "
                       "[x, y, z] in mm");
    double e[3];
    for (int k = 0; k < 3; ++k) {
      e[k] = size[k].get<double>();
      const std::string key = "size_mm/" + std::to_string(k);
      check_range(key, e[k], 0.0, 1e4, true, " mm");
    }
    s.domain.size_m = {e[0] * kMm, e[1] * kMm, e[2] * kMm};
    if (kind == "crack_cube") {
      const auto& crack = field(scene, "crack");
      if (!crack.is_object()) throw InputError(pointer("crack"), "scene.crack must be an object");
      const auto crack_number = [&](const std::string& key) {
        const auto it = crack.find(key);
        if (it == crack.end() || !it->is_number())
          throw InputError(pointer("crack/" + key), "scene.crack." + key + " must be a number");
        return it->get<double>();
      };
      s.crack = crack_geometry(s.domain, crack_number("depth_fraction"),
                               crack_number("width_mm") * kMm);
    }
  } else if (kind == "cylinder") {
    s.domain.kind = ShapeKind::cylinder;
    const double diameter = number(scene, "diameter_mm");
    const double length = number(scene, "length_mm");
    const double hole = number(scene, "hole_diameter_mm");
    check_range("diameter_mm", diameter, 0.0, 1e4, true, " mm");
    check_range("length_mm", length, 0.0, 1e4, true, " mm");
    check_hole(hole, diameter);
    s.domain.radius_m = 0.5 * diameter * kMm;
    s.domain.length_m = length * kMm;
    s.domain.hole_radius_m = 0.5 * hole * kMm;
  } else if (kind == "disk") {
    // Paper I's FEM disk: a slab one particle layer thick; the thickness follows the particles.
    s.domain.kind = ShapeKind::disk;
    const double diameter = number(scene, "diameter_mm");
    const double hole = number(scene, "hole_diameter_mm");
    check_range("diameter_mm", diameter, 0.0, 1e4, true, " mm");
    check_hole(hole, diameter);
    s.domain.radius_m = 0.5 * diameter * kMm;
    s.domain.hole_radius_m = 0.5 * hole * kMm;
  } else {
    throw InputError(pointer("kind"), "scene.kind = \"" + kind +
                                          "\" is not supported; allowed \"box\", \"cylinder\", \"disk\"");
  }

  const double d1 = number(scene, "particle_diameter_mm");
  const double d2 = number(scene, "particle_diameter_2_mm");
  const double f2 = number(scene, "fraction_2");
  check_range("particle_diameter_mm", d1, 0.0, 1000.0, true, " mm");
  check_range("particle_diameter_2_mm", d2, 0.0, 1000.0, false, " mm");
  check_range("fraction_2", f2, 0.0, 1.0, false, "");
  s.diameter_m = d1 * kMm;
  s.diameter_2_m = d2 * kMm;
  s.fraction_2 = f2;
  // A "bidisperse" packing with all or none of the second diameter is monodisperse: say so, so
  // that d_min (the beam width) and the cell sizes come from the particles actually present.
  if (s.diameter_2_m > 0 && f2 >= 1.0) s.diameter_m = s.diameter_2_m;
  if (f2 <= 0.0 || f2 >= 1.0) s.diameter_2_m = 0.0;

  const std::string packing = text(scene, "packing");
  if (packing == "fcc") {
    s.packing = PackingKind::fcc;
  } else if (packing == "random") {
    s.packing = PackingKind::random;
  } else {
    throw InputError(pointer("packing"), "scene.packing = \"" + packing +
                                             "\" is not supported; allowed \"fcc\", \"random\"");
  }
  if (s.packing == PackingKind::fcc && s.bidisperse()) {
    throw InputError(pointer("particle_diameter_2_mm"),
                     "scene.particle_diameter_2_mm = " + fmt(d2) +
                         " mm: an fcc lattice is monodisperse; allowed 0 (or use packing "
                         "\"random\" for a bidisperse packing)");
  }

  if (s.domain.kind == ShapeKind::disk) {
    // One layer of equal spheres in the plane (the (111) plane of an FCC lattice).
    if (s.bidisperse())
      throw InputError(pointer("particle_diameter_2_mm"),
                       "scene.particle_diameter_2_mm = " + fmt(d2) +
                           " mm: a disk is one layer of equal particles; allowed 0");
    if (s.packing != PackingKind::fcc)
      throw InputError(pointer("packing"), "scene.packing = \"" + packing +
                                               "\" is not supported for a disk; allowed \"fcc\" "
                                               "(a triangular layer, the (111) plane of FCC)");
    s.domain.length_m = s.diameter_m;
  }

  s.bond_tolerance = number(scene, "bond_tolerance");
  check_range("bond_tolerance", s.bond_tolerance, 0.0, 1.0, false, "");
  s.beam_width_factor = number(scene, "beam_width_factor");
  check_range("beam_width_factor", s.beam_width_factor, 0.0, 2.0, true, "");

  const double thinnest = s.domain.thinnest_m();
  if (!(s.d_max_m() <= thinnest)) {
    const std::string key =
        s.d_max_m() == s.diameter_m ? "particle_diameter_mm" : "particle_diameter_2_mm";
    throw InputError(pointer(key), "scene." + key + " = " + fmt(s.d_max_m() / kMm) +
                                       " mm does not fit in the " + s.domain.name() +
                                       " (thinnest part " + fmt(thinnest / kMm) +
                                       " mm): no particles; allowed a diameter below " +
                                       fmt(thinnest / kMm) + " mm");
  }
  return s;
}

}  // namespace brisance
