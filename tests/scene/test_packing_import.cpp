// Sphere packings of other programs (scene.packing_file): small hand-written CSV, LAMMPS data
// and Yade text files, read to the numbers they hold; malformed files refused naming the line.
#include <gtest/gtest.h>

#include <string>

#include "engine/common/error.h"
#include "engine/scene/packing_import.h"
#include "engine/scene/scene_builder.h"
#include "scene_fixtures.h"

namespace brisance {
namespace {

ImportedSpheres parse(const std::string& text, const std::string& format, const std::string& unit = "auto",
                      Vec3 offset = {0, 0, 0}) {
  return parse_sphere_text(text, format, unit, offset, "pack.txt");
}

/// The message of the InputError `f` throws (empty when it throws none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/scene/packing_file");
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(PackingImport, CsvHeaderStatesTheUnit) {
  const auto s = parse(
      "# three spheres\n"
      "id,x_mm,y_mm,z_mm,r_mm\n"
      "7,0.5,0.25,1.5,0.05\n"
      "\n"
      "8, 1.0 , 0.5, 1.25, 0.04\r\n"
      "9,2e-1,0.3,0.4,5e-2\n",
      "csv");
  ASSERT_EQ(s.spheres.size(), 3u);
  EXPECT_EQ(s.length_unit, "mm");
  EXPECT_DOUBLE_EQ(s.spheres[0].centre.x, 0.5e-3);
  EXPECT_DOUBLE_EQ(s.spheres[0].centre.z, 1.5e-3);
  EXPECT_DOUBLE_EQ(s.spheres[0].radius_m, 0.05e-3);
  EXPECT_DOUBLE_EQ(s.spheres[1].centre.y, 0.5e-3);
  EXPECT_DOUBLE_EQ(s.spheres[2].centre.x, 0.2e-3);
  EXPECT_EQ(s.lines, (std::vector<std::size_t>{3, 5, 6}));
}

TEST(PackingImport, CsvDiameterColumnsInMicrometresAndAnOffset) {
  const auto s = parse("d_um,z_um,y_um,x_um\n100,10,20,30\n", "csv", "auto", {1e-3, 0, 0});
  ASSERT_EQ(s.spheres.size(), 1u);
  EXPECT_DOUBLE_EQ(s.spheres[0].radius_m, 50e-6);
  EXPECT_DOUBLE_EQ(s.spheres[0].centre.x, 30e-6 + 1e-3);
  EXPECT_DOUBLE_EQ(s.spheres[0].centre.y, 20e-6);
  EXPECT_DOUBLE_EQ(s.spheres[0].centre.z, 10e-6);
}

TEST(PackingImport, CsvWithoutUnitsNeedsTheJobToStateOne) {
  const std::string text = "x,y,z,r\n1,2,3,0.5\n";
  EXPECT_TRUE(has(error_of([&] { parse(text, "csv"); }), "pack.txt line 1: the header does not state its length unit"));
  EXPECT_DOUBLE_EQ(parse(text, "csv", "mm").spheres[0].centre.z, 3e-3);
  // A unit in the job that contradicts the header's is an error, not a silent choice.
  EXPECT_TRUE(has(error_of([] { parse("x_mm,y_mm,z_mm,r_mm\n1,2,3,0.5\n", "csv", "m"); }), "states lengths in mm"));
}

TEST(PackingImport, CsvErrorsNameTheLine) {
  EXPECT_TRUE(has(error_of([] { parse("x_mm,y_mm,z_mm,r_mm\n1,2,3,0.5\n1,2,x3,0.5\n", "csv"); }),
                  "pack.txt line 3: z_mm = \"x3\" is not a finite number"));
  EXPECT_TRUE(has(error_of([] { parse("x_mm,y_mm,z_mm,r_mm\n1,2,3\n", "csv"); }), "line 2: expected 4"));
  EXPECT_TRUE(has(error_of([] { parse("x_mm,y_mm,z_mm,r_mm\n1,2,3,0\n", "csv"); }), "line 2: radius 0"));
  EXPECT_TRUE(has(error_of([] { parse("1,2,3,0.5\n", "csv"); }), "line 1: the first line holds numbers"));
  EXPECT_TRUE(has(error_of([] { parse("x_mm,y_mm,z_m,r_mm\n", "csv"); }), "different units"));
  EXPECT_TRUE(has(error_of([] { parse("x_mm,y_mm,z_mm,r_mm\n1,2,nan,0.5\n", "csv"); }), "not a finite number"));
}

constexpr const char* kLammps =
    "LAMMPS data file via write_data, version 23 Jun 2022, timestep = 0, units = si\n"
    "\n"
    "3 atoms\n"
    "1 atom types\n"
    "\n"
    "0 0.01 xlo xhi\n"
    "0 0.01 ylo yhi\n"
    "0 0.01 zlo zhi\n"
    "\n"
    "Atoms # sphere\n"
    "\n"
    "3 1 0.001 2400 0.003 0.004 0.005 0 0 0\n"
    "1 1 0.002 2400 0.001 0.002 0.003 0 0 0\n"
    "2 1 0.001 2400 0.009 0.001 0.001 -1 0 1\n"
    "\n"
    "Velocities\n"
    "\n"
    "3 0 0 0 0 0 0\n"
    "1 0 0 0 0 0 0\n"
    "2 0 0 0 0 0 0\n";

TEST(PackingImport, LammpsDataFileOfAtomStyleSphere) {
  const auto s = parse(kLammps, "lammps");
  ASSERT_EQ(s.spheres.size(), 3u);
  EXPECT_EQ(s.length_unit, "m");
  // Ordered by atom id; diameter → radius; image flags unwrap the periodic box (10 mm edges).
  EXPECT_DOUBLE_EQ(s.spheres[0].radius_m, 0.001);
  EXPECT_DOUBLE_EQ(s.spheres[0].centre.x, 0.001);
  EXPECT_EQ(s.lines[0], 13u);
  EXPECT_DOUBLE_EQ(s.spheres[1].centre.x, 0.009 - 0.01);
  EXPECT_DOUBLE_EQ(s.spheres[1].centre.z, 0.001 + 0.01);
  EXPECT_DOUBLE_EQ(s.spheres[2].centre.y, 0.004);
  EXPECT_DOUBLE_EQ(s.spheres[2].radius_m, 0.0005);
}

TEST(PackingImport, LammpsUnitsFromTheTitleOrTheJob) {
  std::string cgs = kLammps;
  cgs.replace(cgs.find("units = si"), 10, "units = cgs");
  EXPECT_DOUBLE_EQ(parse(cgs, "lammps").spheres[0].radius_m, 0.001 * 1e-2);
  std::string untitled = kLammps;
  untitled.replace(0, untitled.find('\n'), "hand-made");
  EXPECT_TRUE(has(error_of([&] { parse(untitled, "lammps"); }), "line 1: the title (units = ...) does not state"));
  EXPECT_DOUBLE_EQ(parse(untitled, "lammps", "mm").spheres[0].radius_m, 1e-6);
  std::string lj = kLammps;
  lj.replace(lj.find("units = si"), 10, "units = lj");
  EXPECT_TRUE(has(error_of([&] { parse(lj, "lammps"); }), "\"lj\" has no length unit"));
}

TEST(PackingImport, LammpsErrorsNameTheLine) {
  std::string atomic = kLammps;
  atomic.replace(atomic.find("# sphere"), 8, "# atomic");
  EXPECT_TRUE(has(error_of([&] { parse(atomic, "lammps"); }), "line 10: the Atoms section is atom_style atomic"));
  std::string dup = kLammps;
  dup.replace(dup.find("\n2 1 0.001"), 3, "\n3 ");
  EXPECT_TRUE(has(error_of([&] { parse(dup, "lammps"); }), "line 14: atom-ID 3 appears twice (also on line 12)"));
  std::string short_row = kLammps;
  short_row.replace(short_row.find("0.003 0.004 0.005 0 0 0"), 23, "0.003 0.004");
  EXPECT_TRUE(has(error_of([&] { parse(short_row, "lammps"); }), "line 12: an atom_style sphere row has 7 values"));
  std::string point = kLammps;
  point.replace(point.find("3 1 0.001"), 9, "3 1 0");
  EXPECT_TRUE(has(error_of([&] { parse(point, "lammps"); }), "line 12: diameter 0"));
  std::string fewer = kLammps;
  fewer.replace(fewer.find("3 atoms"), 7, "4 atoms");
  EXPECT_TRUE(has(error_of([&] { parse(fewer, "lammps"); }), "the Atoms section ends after 3 rows"));
  EXPECT_TRUE(has(error_of([] { parse("title\n\nAtoms\n\n1 1 1 1 1 1 1\n", "lammps"); }), "no \"N atoms\" line"));
}

TEST(PackingImport, YadeTextExport) {
  const auto s = parse("#format x_y_z_r\n0.001 0.002 0.003 0.0005\n\n0.004\t0.005 0.006 0.0005\n", "yade");
  ASSERT_EQ(s.spheres.size(), 2u);
  EXPECT_EQ(s.length_unit, "m");  // Yade works in SI
  EXPECT_DOUBLE_EQ(s.spheres[1].centre.y, 0.005);
  EXPECT_EQ(s.lines, (std::vector<std::size_t>{2, 4}));
  // textExt's extra columns are ignored.
  EXPECT_EQ(parse("#format x_y_z_r_matId\n1 2 3 0.5 4\n", "yade", "mm").spheres[0].radius_m, 0.5e-3);
}

TEST(PackingImport, YadeErrorsNameTheLine) {
  EXPECT_TRUE(has(error_of([] { parse("0 0 0 1\n1 2 3\n", "yade"); }), "pack.txt line 2: expected 4 numbers"));
  EXPECT_TRUE(has(error_of([] { parse("0 0 0 1\n1 2 3 r\n", "yade"); }), "line 2: r = \"r\" is not a finite number"));
  EXPECT_TRUE(has(error_of([] { parse("#format id_x_y_z\n1 2 3 4\n", "yade"); }), "line 1: the Yade file's columns"));
}

TEST(PackingImport, FormatFromTheContents) {
  EXPECT_EQ(detect_packing_format(kLammps), "lammps");
  EXPECT_EQ(detect_packing_format("# a comment\nx_mm,y_mm,z_mm,r_mm\n1,2,3,4\n"), "csv");
  EXPECT_EQ(detect_packing_format("#format x_y_z_r\n1e-3 2e-3 3 4\n"), "yade");
}

// The imported spheres become a scene: beams by the scene's bond rule, centres checked against
// the shape.
TEST(PackingImport, SpheresInsideTheShapeAreBondedByTheBondRule) {
  nlohmann::json scene = test::box_scene(1.0, 0.1, "random");
  scene["bond_tolerance"] = 0.1;
  // Two touching spheres and one far away (0.1 mm diameters in a 1 mm cube).
  const auto s = parse("x_mm,y_mm,z_mm,r_mm\n0.3,0.5,0.5,0.05\n0.4,0.5,0.5,0.05\n0.8,0.8,0.8,0.05\n", "csv");
  const SceneGeometry g = geometry_from_spheres(scene, s);
  ASSERT_EQ(g.particles.size(), 3u);
  ASSERT_EQ(g.beams.size(), 1u);
  EXPECT_NEAR(g.beams.rest_length[0], 1e-4, 1e-12);
  EXPECT_DOUBLE_EQ(g.d_min_m, 1e-4);
  const Model m = finish_scene(g, scene, Material{}, 1);
  EXPECT_NEAR(m.particles.mass(0), Material{}.density_kg_m3 * M_PI * 1e-12 / 6, 1e-20);

  const auto outside = parse("x_mm,y_mm,z_mm,r_mm\n0.3,0.5,0.5,0.05\n1.2,0.5,0.5,0.05\n", "csv");
  const std::string why = error_of([&] { geometry_from_spheres(scene, outside); });
  EXPECT_TRUE(has(why, "pack.txt line 3: the sphere centred at (1.2, 0.5, 0.5) mm lies outside the scene's box")) << why;
}

}  // namespace
}  // namespace brisance
