// VTK snapshots read back by VTK itself: Debian's python3-vtk9 through /usr/bin/python3
// (deploy/install-deps.sh installs it; without it these tests fail rather than skip, since the
// files are only worth writing if ParaView can read them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

#include "engine/api/run_job.h"
#include "engine/common/error.h"
#include "engine/io/job_schema.h"
#include "engine/io/vtk_writer.h"
#include "engine/scene/scene_builder.h"

namespace brisance {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Prints what VTK's own XML reader sees, as JSON.
constexpr const char* kReader = R"PY(
import json, sys
import vtk
def read(path):
  r = vtk.vtkXMLPolyDataReader()
  r.SetFileName(path)
  r.Update()
  if r.GetErrorCode() != 0:
    sys.exit("vtk read error %d" % r.GetErrorCode())
  return r.GetOutput()
def describe(pd):
  pts = pd.GetPointData()
  names = [pts.GetArrayName(k) for k in range(pts.GetNumberOfArrays())]
  def arr(name, i):
      a = pts.GetArray(name)
      return [a.GetComponent(i, c) for c in range(a.GetNumberOfComponents())]
  lines = pd.GetLines()
  ids = vtk.vtkIdList()
  ends = []
  lines.InitTraversal()
  while lines.GetNextCell(ids):
      ends.append([ids.GetId(0), ids.GetId(1)])
  fd = pd.GetFieldData()
  field = {}
  for k in range(fd.GetNumberOfArrays()):
      a = fd.GetAbstractArray(k)
      if a.IsA("vtkStringArray"):
          field[a.GetName()] = [a.GetValue(i) for i in range(a.GetNumberOfValues())]
      else:
          field[a.GetName()] = [a.GetComponent(i, 0) for i in range(a.GetNumberOfTuples())]
  out = {"points": pd.GetNumberOfPoints(), "lines": pd.GetNumberOfLines(),
         "verts": pd.GetNumberOfVerts(), "arrays": names, "line_ends": ends,
         "p3": list(pd.GetPoint(3)), "field": field}
  for name in names:
      out[name + "_3"] = arr(name, 3)
  return out
print(json.dumps([describe(read(p)) for p in sys.argv[1:]]))
)PY";

std::string run_python(const fs::path& script, const std::vector<fs::path>& files) {
  std::string cmd = "/usr/bin/python3 ";
  cmd += script.string();
  for (const auto& f : files) {
    cmd += ' ';
    cmd += f.string();
  }
  cmd += " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return "popen failed";
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int rc = ::pclose(pipe);
  return rc == 0 ? out : "exit " + std::to_string(rc) + ": " + out;
}

class VtkWriter : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("brisance_vtk_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "read.py") << kReader;
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// What VTK reads in each file (one python3 start for all of them).
  std::vector<json> read_back(const std::vector<fs::path>& files) {
    const std::string out = run_python(dir_ / "read.py", files);
    try {
      return json::parse(out).get<std::vector<json>>();
    } catch (const std::exception&) {
      ADD_FAILURE() << "python3-vtk9 could not read the files:\n" << out;
      return std::vector<json>(files.size(), json::object());
    }
  }
  json read_back(const fs::path& file) { return read_back(std::vector<fs::path>{file}).front(); }

  /// A small FCC box with some beams broken and the broken ones compacted away, as the kernel
  /// leaves them, a known velocity, angular velocity and displacement on every particle.
  Model broken_box(VtkReference* reference, std::vector<BeamEnds>* expected_broken) {
    json scene = {{"kind", "box"},          {"size_mm", {1.0, 1.0, 1.0}},
                  {"particle_diameter_mm", 0.2}, {"particle_diameter_2_mm", 0},
                  {"fraction_2", 0.5},      {"packing", "fcc"},
                  {"bond_tolerance", 0.1},  {"beam_width_factor", 1.0},
                  {"quiet_mantle", false}};
    Model m = build_scene(scene, Material{}, 1);
    *reference = VtkReference::of(m);
    for (std::size_t b = 0; b < m.beams.size(); b += 5) {
      m.beams.intact[b] = 0;
      expected_broken->push_back({m.beams.i[b], m.beams.j[b]});
    }
    m.beams.compact();
    for (std::size_t i = 0; i < m.particles.size(); ++i) {
      m.particles.set_velocity(i, {1.0 * i, -2.0, 0.5});
      m.particles.set_angular_velocity(i, {0.0, 10.0 * i, -1.0});
      m.particles.px[i] += 1e-6 * i;
    }
    m.particles.region[3] = 2;
    return m;
  }

  fs::path dir_;
};

TEST_F(VtkWriter, BrokenBeamsAreRecoveredAfterCompaction) {
  VtkReference ref;
  std::vector<BeamEnds> expected;
  Model m = broken_box(&ref, &expected);
  const std::vector<BeamEnds> broken = broken_beams(ref.beams, m.beams);
  ASSERT_EQ(broken.size(), expected.size());
  for (std::size_t k = 0; k < broken.size(); ++k) {
    EXPECT_EQ(broken[k].i, expected[k].i);
    EXPECT_EQ(broken[k].j, expected[k].j);
  }
}

TEST_F(VtkWriter, VtkReadsCompressedAndAsciiFiles) {
  VtkReference ref;
  std::vector<BeamEnds> expected;
  Model m = broken_box(&ref, &expected);
  const VtkSnapshot snap = make_snapshot(m, ref, 1234, 5.5e-6);
  // Particle 3's damage counted here from the broken list: its broken beams / its beams.
  double lost3 = 0, had3 = 0;
  for (const BeamEnds& e : ref.beams) had3 += e.i == 3 || e.j == 3;
  for (const BeamEnds& e : expected) lost3 += e.i == 3 || e.j == 3;
  ASSERT_GT(lost3, 0) << "pick a particle that lost a beam";
  write_vtp(dir_ / "z.vtp", snap, VtkEncoding::compressed);
  write_vtp(dir_ / "a.vtp", snap, VtkEncoding::ascii);
  for (const json& got : read_back({dir_ / "z.vtp", dir_ / "a.vtp"})) {
    ASSERT_TRUE(got.contains("points"));
    EXPECT_EQ(got["points"].get<std::size_t>(), m.particles.size());
    EXPECT_EQ(got["verts"].get<std::size_t>(), m.particles.size());
    EXPECT_EQ(got["lines"].get<std::size_t>(), expected.size());
    EXPECT_EQ(got["arrays"], json({"fragment_id", "fragment_size", "damage", "velocity", "angular_velocity",
                                   "displacement", "radius", "tag", "region"}));
    EXPECT_DOUBLE_EQ(got["velocity_3"][0].get<double>(), 3.0);
    EXPECT_DOUBLE_EQ(got["velocity_3"][1].get<double>(), -2.0);
    EXPECT_DOUBLE_EQ(got["velocity_3"][2].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(got["angular_velocity_3"][1].get<double>(), 30.0);
    EXPECT_DOUBLE_EQ(got["angular_velocity_3"][2].get<double>(), -1.0);
    EXPECT_DOUBLE_EQ(got["displacement_3"][0].get<double>(), m.particles.px[3] - ref.x0[3]);
    EXPECT_NEAR(got["displacement_3"][0].get<double>(), 3e-6, 1e-15);
    EXPECT_EQ(got["displacement_3"][1].get<double>(), 0.0);
    EXPECT_FLOAT_EQ(got["damage_3"][0].get<float>(), static_cast<float>(lost3 / had3));
    EXPECT_DOUBLE_EQ(got["radius_3"][0].get<double>(), m.particles.radius[3]);
    EXPECT_EQ(got["region_3"][0].get<double>(), 2);
    EXPECT_EQ(got["tag_3"][0].get<double>(), m.particles.tag[3]);
    EXPECT_EQ(got["fragment_id_3"][0].get<double>(), snap.fragment_id[3]);
    EXPECT_EQ(got["fragment_size_3"][0].get<double>(), snap.fragment_size[3]);
    EXPECT_DOUBLE_EQ(got["p3"][0].get<double>(), m.particles.px[3]);
    EXPECT_DOUBLE_EQ(got["p3"][2].get<double>(), m.particles.pz[3]);
    ASSERT_EQ(got["line_ends"].size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(got["line_ends"][k][0].get<std::uint32_t>(), expected[k].i);
      EXPECT_EQ(got["line_ends"][k][1].get<std::uint32_t>(), expected[k].j);
    }
    // Field data: the time in µs, the step, and what each tag bit means.
    EXPECT_DOUBLE_EQ(got["field"]["TimeValue"][0].get<double>(), 5.5);
    EXPECT_EQ(got["field"]["step"][0].get<double>(), 1234);
    const json bits = got["field"]["tag_bits"];
    ASSERT_EQ(bits.size(), std::size(tag::bits));
    EXPECT_EQ(bits[0].get<std::string>().rfind("1 free_surface: ", 0), 0u) << bits[0];
    EXPECT_EQ(bits[1].get<std::string>().rfind("2 lost_beam: ", 0), 0u) << bits[1];
    EXPECT_EQ(bits[4].get<std::string>().rfind("16 load_surface: ", 0), 0u) << bits[4];
  }
  // Compressed appended data is far smaller than the ascii text (and than raw base64).
  EXPECT_LT(fs::file_size(dir_ / "z.vtp"), fs::file_size(dir_ / "a.vtp") / 2);
}

TEST_F(VtkWriter, FragmentSizesSumToTheParticles) {
  VtkReference ref;
  std::vector<BeamEnds> expected;
  Model m = broken_box(&ref, &expected);
  // Cut one particle loose: it becomes a fragment of one, wholly damaged.
  for (std::size_t b = 0; b < m.beams.size(); ++b)
    if (m.beams.i[b] == 0 || m.beams.j[b] == 0) m.beams.intact[b] = 0;
  const VtkSnapshot snap = make_snapshot(m, ref, 0, 0.0);
  EXPECT_EQ(snap.fragment_size[0], 1u);
  EXPECT_EQ(snap.damage[0], 1.0f);
  std::map<std::uint32_t, std::uint32_t> size_of;
  for (std::size_t i = 0; i < m.particles.size(); ++i) size_of[snap.fragment_id[i]] = snap.fragment_size[i];
  std::size_t total = 0;
  for (const auto& [f, s] : size_of) total += s;
  EXPECT_EQ(total, m.particles.size());
}

std::vector<std::string> pvd_attribute(const fs::path& pvd, const std::string& name) {
  std::ifstream in(pvd);
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::string> out;
  const std::string key = name + "=\"";
  for (std::size_t at = 0; (at = text.str().find(key, at)) != std::string::npos;) {
    at += key.size();
    out.push_back(text.str().substr(at, text.str().find('"', at) - at));
  }
  return out;
}

// The job path: snapshots at the steps nearest output.vtk_times_us and the multiples of
// vtk_every_us (checked every step, so within half a step of each), and at the end; the .pvd
// and each file's TimeValue give the step's time. A new run clears an earlier run's files.
TEST_F(VtkWriter, RunJobWritesSnapshotsAtTheRequestedTimes) {
  json job = {{"name", "vtk"},
              {"scene", {{"kind", "box"}, {"size_mm", {0.6, 0.6, 0.6}}, {"particle_diameter_mm", 0.1}}},
              {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 1000}}},
              {"run", {{"t_end_us", 2}}},
              {"analysis", {{"fit", "none"}}},
              {"output", {{"vtk_times_us", {0.31, 0.77, 5.0}}, {"vtk_every_us", 0.5}, {"vtk_final", true}}}};
  const fs::path run = dir_ / "run";
  fs::create_directories(run / "vtk");
  std::ofstream(run / "vtk" / "step_999999.vtp") << "an earlier run's";
  std::ofstream(run / "vtk" / "notes.txt") << "the user's";
  RunControl control;
  control.output_dir = run.string();
  std::vector<std::string> warnings;
  control.on_event = [&](EventLevel level, const std::string& m) {
    if (level == EventLevel::warning) warnings.push_back(m);
  };
  const json result = run_job(job, control);
  const double dt_us = result["dt_s"].get<double>() * 1e6;
  const std::vector<double> asked = {0.0, 0.31, 0.5, 0.77, 1.0, 1.5, 2.0};
  ASSERT_TRUE(result.contains("vtk"));
  EXPECT_EQ(result["vtk"]["files"], asked.size());
  const std::vector<std::string> files = pvd_attribute(run / "snapshots.pvd", "file");
  const std::vector<std::string> times = pvd_attribute(run / "snapshots.pvd", "timestep");
  ASSERT_EQ(files.size(), asked.size());
  ASSERT_EQ(times.size(), asked.size());
  std::vector<fs::path> paths;
  for (const auto& f : files) paths.push_back(run / f);
  const std::vector<json> read = read_back(paths);
  for (std::size_t k = 0; k < asked.size(); ++k) {
    const double t = std::stod(times[k]);
    EXPECT_LE(std::abs(t - asked[k]), 0.5 * dt_us * (1 + 1e-9)) << "asked " << asked[k] << " got " << t;
    EXPECT_DOUBLE_EQ(result["vtk"]["times_us"][k].get<double>(), t);
    EXPECT_EQ(files[k].rfind("vtk/step_", 0), 0u) << files[k];
    const json& got = read[k];
    EXPECT_NEAR(got["field"]["TimeValue"][0].get<double>(), t, 1e-9 * t + 1e-12) << files[k];
    EXPECT_NEAR(got["field"]["step"][0].get<double>() * dt_us, t, 1e-9 * t + 1e-12) << files[k];
  }
  // 5 µs lies past t_end: no file, a warning.
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("5 us"), std::string::npos) << warnings[0];
  // The earlier run's snapshot is gone, the user's own file is not.
  EXPECT_FALSE(fs::exists(run / "vtk" / "step_999999.vtp"));
  EXPECT_TRUE(fs::exists(run / "vtk" / "notes.txt"));
  std::size_t vtp = 0;
  for (const auto& f : fs::directory_iterator(run / "vtk")) vtp += f.path().extension() == ".vtp";
  EXPECT_EQ(vtp, asked.size());
  // The last one is the end state: as many lines as the run broke beams.
  const json& last = read.back();
  EXPECT_EQ(last["lines"].get<std::uint64_t>(), result["broken_beams"].get<std::uint64_t>());
  EXPECT_GT(last["lines"].get<std::uint64_t>(), 0u);
  const json& first = read.front();
  EXPECT_EQ(first["lines"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(first["displacement_3"], json({0.0, 0.0, 0.0}));
  // No directory, no files (the service path).
  const json quiet = run_job(job, RunControl{});
  EXPECT_FALSE(quiet.contains("vtk"));
}

TEST(VtkOutputSchema, DefaultsAndRefusals) {
  const json filled = validate_job({{"name", "x"}});
  EXPECT_EQ(filled["output"]["vtk_times_us"], json::array());
  EXPECT_EQ(filled["output"]["vtk_final"], false);
  try {
    validate_job({{"output", {{"vtk_times_us", {5, -1}}}}});
    FAIL() << "a negative snapshot time was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer().rfind("/output/vtk_times_us", 0), 0u) << e.pointer();
  }
  EXPECT_EQ(filled["output"]["vtk_every_us"], 0);
  EXPECT_EQ(validate_job({{"output", {{"vtk_every_us", 5}}}})["output"]["vtk_every_us"], 5);
  EXPECT_THROW(validate_job({{"output", {{"vtk_every_us", -1}}}}), InputError);
  EXPECT_THROW(validate_job({{"output", {{"vtk_every", 5}}}}), InputError);
}

}  // namespace
}  // namespace brisance
