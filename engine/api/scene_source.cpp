#include "engine/api/scene_source.h"

#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>

#include "engine/common/error.h"
#include "engine/io/packing_file.h"
#include "engine/scene/packing_import.h"

namespace brisance {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kField = "/scene/packing_file";

/// Scene fields that do not change the geometry: a packing file made with other values of
/// these serves the job as well.
bool geometry_field(const std::string& key) {
  static const char* const others[] = {"beam_width_factor", "quiet_mantle",  "packing_file",
                                       "packing_format",    "packing_length_unit", "packing_offset_mm"};
  return std::find_if(std::begin(others), std::end(others), [&](const char* k) { return key == k; }) ==
         std::end(others);
}

std::string packing_path(const json& scene) { return scene.value("packing_file", std::string()); }

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(kField, "cannot open " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// The format the job asks for, or the one the file's contents show.
std::string file_format(const json& scene, const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw InputError(kField, "scene.packing_file = \"" + path + "\": no such file");
  const std::string asked = scene.value("packing_format", std::string("auto"));
  if (asked != "auto") return asked;
  if (looks_like_packing_file(path)) return "brisance";
  std::ifstream in(path, std::ios::binary);
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return detect_packing_format(head);
}

std::uint32_t file_crc32(const std::string& path) {
  const std::string bytes = read_text(path);
  return static_cast<std::uint32_t>(
      crc32_z(crc32_z(0, nullptr, 0), reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

/// Refuses a brisance packing file made for another scene, naming the first field that differs.
void check_same_scene(const json& job_scene, const json& file_scene, const std::string& path) {
  for (const json* side : {&job_scene, &file_scene})
    for (auto it = side->begin(); it != side->end(); ++it) {
      if (!geometry_field(it.key())) continue;
      const json mine = job_scene.value(it.key(), json()), theirs = file_scene.value(it.key(), json());
      if (mine == theirs) continue;
      throw InputError("/scene/" + it.key(),
                       "scene." + it.key() + " = " + (mine.is_null() ? "(absent)" : mine.dump()) +
                           ", but the packing file " + path + " was made for scene." + it.key() + " = " +
                           (theirs.is_null() ? "(absent)" : theirs.dump()) +
                           "; give the job the scene the packing was made for, or make a new one with "
                           "`brisance pack`");
    }
}

JobGeometry read_native(const json& scene, const std::string& path) {
  PackingContents c = read_packing(path);
  check_same_scene(scene, c.record.value("scene", json::object()), path);
  JobGeometry out;
  SceneGeometry& g = out.geometry;
  g.particles = std::move(c.particles);
  g.beams = std::move(c.beams);
  g.d_min_m = c.record.at("d_min_m").get<double>();
  g.d_max_m = c.record.at("d_max_m").get<double>();
  g.free_surface_particles = c.record.at("free_surface_particles").get<std::size_t>();
  const json& crack = c.record.at("crack");
  g.crack.beams_removed = crack.at("beams_removed").get<std::size_t>();
  g.crack.upper_flank = crack.at("upper_flank").get<std::size_t>();
  g.crack.lower_flank = crack.at("lower_flank").get<std::size_t>();
  out.source = {{"path", path}, {"format", "brisance"}, {"length_unit", "m"},
                {"spheres", g.particles.size()}, {"made_with_seed", c.record.at("seed")},
                {"made_from", c.record.value("source", json("built"))}};
  return out;
}

JobGeometry read_text_packing(const json& scene, const std::string& path, const std::string& format,
                              const StageMonitor& monitor) {
  const json& offset = scene.value("packing_offset_mm", json::array({0, 0, 0}));
  const Vec3 offset_m{offset[0].get<double>() * 1e-3, offset[1].get<double>() * 1e-3,
                      offset[2].get<double>() * 1e-3};
  const ImportedSpheres spheres = parse_sphere_text(
      read_text(path), format, scene.value("packing_length_unit", std::string("auto")), offset_m, path);
  JobGeometry out;
  out.geometry = geometry_from_spheres(scene, spheres, monitor);
  out.source = {{"path", path}, {"format", format}, {"length_unit", spheres.length_unit},
                {"spheres", spheres.spheres.size()}, {"offset_mm", offset}};
  return out;
}

json geometry_record(const SceneGeometry& g, const json& job, const json& source) {
  return {{"scene", job["scene"]},
          {"seed", job["seed"]},
          {"d_min_m", g.d_min_m},
          {"d_max_m", g.d_max_m},
          {"free_surface_particles", g.free_surface_particles},
          {"crack",
           {{"beams_removed", g.crack.beams_removed},
            {"upper_flank", g.crack.upper_flank},
            {"lower_flank", g.crack.lower_flank}}},
          {"source", source.is_null() ? json("built") : source}};
}

}  // namespace

JobGeometry job_geometry(const json& job, std::uint64_t seed, const StageMonitor& monitor) {
  const json& scene = job["scene"];
  const std::string path = packing_path(scene);
  if (path.empty()) return {build_geometry(scene, seed, monitor), nullptr};
  const std::string format = file_format(scene, path);
  JobGeometry out = format == "brisance" ? read_native(scene, path) : read_text_packing(scene, path, format, monitor);
  out.source["crc32"] = file_crc32(path);
  return out;
}

Model build_job_scene(const json& job, const Material& material, std::uint64_t seed, SceneSummary* summary,
                      const StageMonitor& monitor) {
  JobGeometry g = job_geometry(job, seed, monitor);
  Model model = finish_scene(std::move(g.geometry), job["scene"], material, seed, summary);
  if (summary) {
    summary->packing_file = g.source;
    if (!g.source.is_null() && g.source["format"] != "brisance") summary->packing = "imported";
  }
  return model;
}

SceneEstimate estimate_job_scene(const json& job) {
  const json& scene = job["scene"];
  const std::string path = packing_path(scene);
  if (path.empty()) return estimate_scene(scene);
  const std::string format = file_format(scene, path);
  if (format == "brisance") {
    const PackingContents c = read_packing(path);
    return {c.particles.size(), c.beams.size()};
  }
  // A text packing: one sphere a data line; beams per particle as the scene's own estimate has them.
  std::istringstream in(read_text(path));
  std::uint64_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  const SceneEstimate shape = estimate_scene(scene);
  const double beams_per_particle =
      shape.particles > 0 ? static_cast<double>(shape.beams) / static_cast<double>(shape.particles) : 0.0;
  return {lines, static_cast<std::uint64_t>(beams_per_particle * static_cast<double>(lines))};
}

json write_job_packing(const json& job, const fs::path& path) {
  const JobGeometry g = job_geometry(job, job["seed"].get<std::uint64_t>());
  json record = geometry_record(g.geometry, job, g.source);
  write_packing(path, record, g.geometry.particles, g.geometry.beams);
  record["particles"] = g.geometry.particles.size();
  record["beams"] = g.geometry.beams.size();
  return record;
}

}  // namespace brisance
