// Packings built once and read back (brisance pack, scene.packing_file): a run from the file
// gives the bits of building in place; a file made for another scene, or damaged, is refused;
// a text packing of the scene's own spheres reproduces the in-place run.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/api/run_job.h"
#include "engine/api/scene_source.h"
#include "engine/io/job_schema.h"
#include "engine/io/packing_file.h"
#include "engine/scene/scene_builder.h"

namespace brisance {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

/// A random packing torn by an expansion: a few hundred particles, under a second.
json tiny_job() {
  return {{"name", "packing"},
          {"seed", 7},
          {"scene",
           {{"kind", "box"}, {"size_mm", {0.8, 0.8, 0.8}}, {"particle_diameter_mm", 0.1},
            {"particle_diameter_2_mm", 0.08}, {"fraction_2", 0.3}, {"packing", "random"}}},
          {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 10000}}},
          {"run", {{"t_end_us", 3}}},
          {"analysis", {{"fit", "none"}}}};
}

/// A crack cube (regions, crack cut, flank tags) loaded on its flanks.
json tiny_crack_cube() {
  return {{"name", "packing crack"},
          {"seed", 3},
          {"scene",
           {{"kind", "crack_cube"}, {"size_mm", 0.8}, {"particle_diameter_mm", 0.1}, {"packing", "random"},
            {"crack", {{"depth_fraction", 0.5}, {"width_mm", 0.4}}}}},
          {"load", {{"kind", "crack_pressure"}, {"P_app_MPa", 5.0}, {"duration_us", 2.0}}},
          {"run", {{"t_end_us", 2}}},
          {"analysis", {{"fit", "none"}}}};
}

class PackingFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "brisance-pack-XXXXXX").string();
    dir_ = ::mkdtemp(templ.data());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path pack(const json& job, const std::string& name = "scene.bpk") {
    const fs::path p = dir_ / name;
    write_job_packing(validate_job(job), p);
    return p;
  }
  static json reading(json job, const fs::path& file) {
    job["scene"]["packing_file"] = file.string();
    return job;
  }
  fs::path dir_;
};

void expect_same_run(const json& a, const json& b) {
  ASSERT_EQ(a["status"], "succeeded");
  ASSERT_EQ(b["status"], "succeeded");
  EXPECT_EQ(a["state_hash"], b["state_hash"]);
  EXPECT_EQ(a["energy"], b["energy"]);
  EXPECT_EQ(a["fragments"], b["fragments"]);
  EXPECT_EQ(a["broken_beams"], b["broken_beams"]);
  EXPECT_EQ(a["dt_s"], b["dt_s"]);
  for (const char* key : {"particles", "beams", "weak_beams", "free_surface_particles", "packing_fraction",
                          "d_min_m", "d_max_m", "crack"})
    EXPECT_EQ(a["scene"].value(key, json()), b["scene"].value(key, json())) << key;
}

TEST_F(PackingFile, RunFromTheFileGivesTheBitsOfBuildingInPlace) {
  const json job = tiny_job();
  const json in_place = run_job(job);
  const fs::path file = pack(job);
  const json from_file = run_job(reading(job, file));
  expect_same_run(in_place, from_file);
  EXPECT_GT(from_file["broken_beams"].get<int>(), 0) << "the test wants fracture";
  const json& source = from_file["scene"]["packing_file"];
  EXPECT_EQ(source["format"], "brisance");
  EXPECT_EQ(source["spheres"], in_place["scene"]["particles"]);
  EXPECT_EQ(source["made_with_seed"], 7);
}

TEST_F(PackingFile, CrackCubeRegionsAndCutSurviveTheFile) {
  const json job = tiny_crack_cube();
  const json in_place = run_job(job);
  expect_same_run(in_place, run_job(reading(job, pack(job))));
  EXPECT_GT(in_place["scene"]["crack"]["beams_removed"].get<int>(), 0);
}

// The material and the seed of the job that reads the file give masses and weak beams, so one
// packing serves runs of other materials, and still matches building in place.
TEST_F(PackingFile, AnotherMaterialReadsTheSamePacking) {
  const fs::path file = pack(tiny_job());
  json other = tiny_job();
  other["material"] = {{"E_GPa", 40.0}, {"density_kg_m3", 2000.0}, {"weak_fraction", 0.3}};
  expect_same_run(run_job(other), run_job(reading(other, file)));
}

TEST_F(PackingFile, FileMadeForAnotherSceneIsRefusedNamingTheField) {
  const fs::path file = pack(tiny_job());
  json other = tiny_job();
  other["scene"]["size_mm"] = {0.9, 0.8, 0.8};
  try {
    run_job(reading(other, file));
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/scene/size_mm");
    EXPECT_NE(std::string(e.what()).find("was made for scene.size_mm = [0.8,0.8,0.8]"), std::string::npos)
        << e.what();
  }
  // Fields that do not change the geometry may differ.
  other = tiny_job();
  other["scene"]["beam_width_factor"] = 0.8;
  EXPECT_EQ(run_job(reading(other, file))["status"], "succeeded");
}

TEST_F(PackingFile, DamagedOrCutFilesAreRefused) {
  const fs::path file = pack(tiny_job());
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto refused = [&](const std::string& content, const std::string& words) {
    const fs::path bad = dir_ / "bad.bpk";
    std::ofstream(bad, std::ios::binary) << content;
    try {
      read_packing(bad);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.pointer(), bad.string());
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  refused(flipped, "damaged");
  refused(bytes.substr(0, bytes.size() - 100), "cut short");
  refused("x_mm,y_mm\n", "not a brisance packing file");
  std::string other_format = bytes;
  other_format[16] = static_cast<char>(kPackingFormat + 1);
  refused(other_format, "packing file format " + std::to_string(kPackingFormat + 1));
  EXPECT_NO_THROW(read_packing(file));
}

// A text packing holding exactly the scene's own spheres (in metres, all 17 digits) builds the
// same beams and tags, so the run matches building in place bit for bit: the import path does
// what the builder does once the spheres are placed.
TEST_F(PackingFile, CsvOfTheScenesOwnSpheresReproducesTheRun) {
  json job = tiny_job();
  job["scene"]["packing"] = "fcc";
  job["scene"].erase("particle_diameter_2_mm");
  job["scene"].erase("fraction_2");
  const json validated = validate_job(job);
  const SceneGeometry g = build_geometry(validated["scene"], 7);
  const fs::path csv = dir_ / "spheres.csv";
  {
    std::FILE* f = std::fopen(csv.c_str(), "w");
    std::fprintf(f, "# the fcc scene's spheres\nx_m,y_m,z_m,r_m\n");
    for (std::size_t i = 0; i < g.particles.size(); ++i)
      std::fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", g.particles.px[i], g.particles.py[i], g.particles.pz[i],
                   g.particles.radius[i]);
    std::fclose(f);
  }
  const json in_place = run_job(job);
  const json imported = run_job(reading(job, csv));
  EXPECT_EQ(in_place["state_hash"], imported["state_hash"]);
  EXPECT_EQ(in_place["fragments"], imported["fragments"]);
  EXPECT_EQ(imported["scene"]["packing_file"]["format"], "csv");
  EXPECT_EQ(imported["scene"]["packing_file"]["length_unit"], "m");
  EXPECT_EQ(imported["scene"]["packing"], "imported");
  // Converted once into a brisance file, the import runs the same again.
  const json converted = run_job(reading(job, pack(reading(job, csv), "converted.bpk")));
  EXPECT_EQ(converted["state_hash"], in_place["state_hash"]);
}

TEST_F(PackingFile, MissingFileIsAnInputError) {
  try {
    run_job(reading(tiny_job(), dir_ / "nowhere.csv"));
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/scene/packing_file");
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace brisance
