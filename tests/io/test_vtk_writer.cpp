// VTK snapshots read back by VTK itself: Debian's python3-vtk9 through /usr/bin/python3
// (deploy/install-deps.sh installs it; without it these tests fail rather than skip, since the
// files are only worth writing if ParaView can read them).
#include <gtest/gtest.h>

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
r = vtk.vtkXMLPolyDataReader()
r.SetFileName(sys.argv[1])
r.Update()
if r.GetErrorCode() != 0:
    sys.exit("vtk read error %d" % r.GetErrorCode())
pd = r.GetOutput()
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
out = {"points": pd.GetNumberOfPoints(), "lines": pd.GetNumberOfLines(),
       "verts": pd.GetNumberOfVerts(), "arrays": names, "line_ends": ends,
       "p3": list(pd.GetPoint(3))}
for name in names:
    out[name + "_3"] = arr(name, 3)
print(json.dumps(out))
)PY";

std::string run_python(const fs::path& script, const fs::path& file) {
  const std::string cmd = "/usr/bin/python3 " + script.string() + " " + file.string() + " 2>&1";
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

  json read_back(const fs::path& file) {
    const std::string out = run_python(dir_ / "read.py", file);
    try {
      return json::parse(out);
    } catch (const std::exception&) {
      ADD_FAILURE() << "python3-vtk9 could not read " << file << ":\n" << out;
      return json::object();
    }
  }

  /// A small FCC box with some beams broken and the broken ones compacted away, as the kernel
  /// leaves them, and a known velocity on every particle.
  Model broken_box(std::vector<BeamEnds>* initial, std::vector<BeamEnds>* expected_broken) {
    json scene = {{"kind", "box"},          {"size_mm", {1.0, 1.0, 1.0}},
                  {"particle_diameter_mm", 0.2}, {"particle_diameter_2_mm", 0},
                  {"fraction_2", 0.5},      {"packing", "fcc"},
                  {"bond_tolerance", 0.1},  {"beam_width_factor", 1.0},
                  {"quiet_mantle", false}};
    Model m = build_scene(scene, Material{}, 1);
    *initial = beam_ends(m.beams);
    for (std::size_t b = 0; b < m.beams.size(); b += 5) {
      m.beams.intact[b] = 0;
      expected_broken->push_back({m.beams.i[b], m.beams.j[b]});
    }
    m.beams.compact();
    for (std::size_t i = 0; i < m.particles.size(); ++i)
      m.particles.set_velocity(i, {1.0 * i, -2.0, 0.5});
    m.particles.region[3] = 2;
    return m;
  }

  fs::path dir_;
};

TEST_F(VtkWriter, BrokenBeamsAreRecoveredAfterCompaction) {
  std::vector<BeamEnds> initial, expected;
  Model m = broken_box(&initial, &expected);
  const std::vector<BeamEnds> broken = broken_beams(initial, m.beams);
  ASSERT_EQ(broken.size(), expected.size());
  for (std::size_t k = 0; k < broken.size(); ++k) {
    EXPECT_EQ(broken[k].i, expected[k].i);
    EXPECT_EQ(broken[k].j, expected[k].j);
  }
}

TEST_F(VtkWriter, VtkReadsBinaryAndAsciiFiles) {
  std::vector<BeamEnds> initial, expected;
  Model m = broken_box(&initial, &expected);
  const VtkSnapshot snap = make_snapshot(m, initial);
  for (VtkEncoding enc : {VtkEncoding::binary, VtkEncoding::ascii}) {
    const fs::path file = dir_ / (enc == VtkEncoding::binary ? "b.vtp" : "a.vtp");
    write_vtp(file, snap, enc);
    const json got = read_back(file);
    ASSERT_TRUE(got.contains("points")) << file;
    EXPECT_EQ(got["points"].get<std::size_t>(), m.particles.size());
    EXPECT_EQ(got["verts"].get<std::size_t>(), m.particles.size());
    EXPECT_EQ(got["lines"].get<std::size_t>(), expected.size());
    EXPECT_EQ(got["arrays"], json({"fragment_id", "fragment_size", "velocity", "radius", "tag", "region"}));
    EXPECT_DOUBLE_EQ(got["velocity_3"][0].get<double>(), 3.0);
    EXPECT_DOUBLE_EQ(got["velocity_3"][1].get<double>(), -2.0);
    EXPECT_DOUBLE_EQ(got["velocity_3"][2].get<double>(), 0.5);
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
  }
}

TEST_F(VtkWriter, FragmentSizesSumToTheParticles) {
  std::vector<BeamEnds> initial, expected;
  Model m = broken_box(&initial, &expected);
  // Cut one particle loose: it becomes a fragment of one.
  for (std::size_t b = 0; b < m.beams.size(); ++b)
    if (m.beams.i[b] == 0 || m.beams.j[b] == 0) m.beams.intact[b] = 0;
  const VtkSnapshot snap = make_snapshot(m, initial);
  EXPECT_EQ(snap.fragment_size[0], 1u);
  std::map<std::uint32_t, std::uint32_t> size_of;
  for (std::size_t i = 0; i < m.particles.size(); ++i) size_of[snap.fragment_id[i]] = snap.fragment_size[i];
  std::size_t total = 0;
  for (const auto& [f, s] : size_of) total += s;
  EXPECT_EQ(total, m.particles.size());
}

// The job path: output.vtk_times_us and vtk_final through run_job into DIR/vtk and a .pvd.
TEST_F(VtkWriter, RunJobWritesSnapshotsAndCollection) {
  json job = {{"name", "vtk"},
              {"scene", {{"kind", "box"}, {"size_mm", {0.6, 0.6, 0.6}}, {"particle_diameter_mm", 0.1}}},
              {"load", {{"kind", "expansion"}, {"strain_rate_per_s", 1000}}},
              {"run", {{"t_end_us", 2}}},
              {"analysis", {{"fit", "none"}}},
              {"output", {{"vtk_times_us", {0.0, 1.0}}, {"vtk_final", true}}}};
  RunControl control;
  control.output_dir = (dir_ / "run").string();
  const json result = run_job(job, control);
  ASSERT_TRUE(result.contains("vtk"));
  EXPECT_EQ(result["vtk"]["files"], 3);
  std::ifstream pvd(dir_ / "run" / "snapshots.pvd");
  std::stringstream text;
  text << pvd.rdbuf();
  std::vector<std::string> files;
  for (std::size_t at = 0; (at = text.str().find("file=\"", at)) != std::string::npos;) {
    at += 6;
    files.push_back(text.str().substr(at, text.str().find('"', at) - at));
  }
  ASSERT_EQ(files.size(), 3u) << text.str();
  for (const auto& f : files) {
    EXPECT_EQ(f.rfind("vtk/step_", 0), 0u) << f;
    EXPECT_TRUE(fs::exists(dir_ / "run" / f)) << f;
  }
  // The last one is the end state: as many lines as the run broke beams.
  const json last = read_back(dir_ / "run" / files.back());
  EXPECT_EQ(last["lines"].get<std::uint64_t>(), result["broken_beams"].get<std::uint64_t>());
  EXPECT_GT(last["lines"].get<std::uint64_t>(), 0u);
  const json first = read_back(dir_ / "run" / files.front());
  EXPECT_EQ(first["lines"].get<std::uint64_t>(), 0u);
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
  EXPECT_THROW(validate_job({{"output", {{"vtk_every_us", 5}}}}), InputError);
}

}  // namespace
}  // namespace brisance
