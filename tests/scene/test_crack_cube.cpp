// The crack cube's pre-cut crack (Paper IV Fig. 4a): which beams the cut removes, the flanks it
// marks, and the one-number cube edge of scene.size_mm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <utility>

#include "engine/common/error.h"
#include "engine/io/job_schema.h"
#include "engine/scene/crack_cut.h"
#include "engine/scene/scene_builder.h"
#include "engine/scene/scene_spec.h"

namespace brisance {
namespace {

using json = nlohmann::json;
using Pair = std::pair<std::uint32_t, std::uint32_t>;

constexpr double kD_mm = 0.1;

/// A validated crack-cube scene: a 1 mm cube of 0.1 mm random particles (about 1000).
json crack_scene(double depth_fraction = 0.5, double width_mm = 0.6, double edge_mm = 1.0) {
  json job = {{"scene",
               {{"kind", "crack_cube"},
                {"size_mm", edge_mm},
                {"particle_diameter_mm", kD_mm},
                {"packing", "random"},
                {"crack", {{"depth_fraction", depth_fraction}, {"width_mm", width_mm}}}}}};
  return validate_job(job)["scene"];
}

json same_box(json scene) {
  scene["kind"] = "box";
  return scene;
}

std::set<Pair> pairs(const BeamStore& b) {
  std::set<Pair> s;
  for (std::size_t k = 0; k < b.size(); ++k) s.insert({b.i[k], b.j[k]});
  return s;
}

struct Built {
  Model box, cracked;
  CrackGeometry crack;
  explicit Built(const json& scene)
      : box(build_scene(same_box(scene), Material{}, 7)),
        cracked(build_scene(scene, Material{}, 7)),
        crack(*parse_scene(scene).crack) {}
};

TEST(CrackCube, CutRemovesExactlyTheBeamsAcrossTheCrack) {
  const Built b(crack_scene());
  const ParticleStore& p = b.cracked.particles;
  // The cut renumbers nothing: the uncut box of the same seed has the same particles.
  ASSERT_EQ(p.size(), b.box.particles.size());
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(p.pz[i], b.box.particles.pz[i]);

  const std::set<Pair> kept = pairs(b.cracked.beams);
  std::size_t cut = 0;
  for (std::size_t k = 0; k < b.box.beams.size(); ++k) {
    const std::uint32_t i = b.box.beams.i[k], j = b.box.beams.j[k];
    const bool crosses = b.crack.cuts(p.position(i), p.position(j));
    cut += crosses;
    // No beam across the crack survives; every other beam does.
    EXPECT_EQ(kept.count({i, j}), crosses ? 0u : 1u) << i << "-" << j;
  }
  EXPECT_GT(cut, 50u);
  EXPECT_EQ(kept.size() + cut, b.box.beams.size());
  for (std::size_t k = 0; k < b.cracked.beams.size(); ++k)
    EXPECT_FALSE(b.crack.cuts(p.position(b.cracked.beams.i[k]), p.position(b.cracked.beams.j[k])));
}

TEST(CrackCube, SummaryReportsTheCut) {
  const json scene = crack_scene();
  SceneSummary summary;
  const Model cracked = build_scene(scene, Material{}, 7, &summary);
  const Model box = build_scene(same_box(scene), Material{}, 7);
  const json j = summary.to_json();
  ASSERT_TRUE(j.contains("crack")) << j.dump();
  EXPECT_EQ(j["crack"]["beams_removed"].get<std::size_t>(), box.beams.size() - cracked.beams.size());
  std::size_t upper = 0, lower = 0;
  for (std::size_t i = 0; i < cracked.particles.size(); ++i) {
    upper += cracked.particles.region[i] == crack_region::upper_flank;
    lower += cracked.particles.region[i] == crack_region::lower_flank;
  }
  EXPECT_EQ(j["crack"]["upper_flank_particles"].get<std::size_t>(), upper);
  EXPECT_EQ(j["crack"]["lower_flank_particles"].get<std::size_t>(), lower);
  EXPECT_GT(upper, 0u);
  EXPECT_NEAR(j["crack"]["area_m2"].get<double>(), parse_scene(scene).crack->area_m2(), 1e-18);
  SceneSummary plain;
  build_scene(same_box(scene), Material{}, 7, &plain);
  EXPECT_FALSE(plain.to_json().contains("crack"));
}

TEST(CrackCube, FlanksLieOnTheirSidesOfThePlaneAndAreFreeSurface) {
  const Built b(crack_scene());
  const ParticleStore& p = b.cracked.particles;
  const double d = kD_mm * 1e-3;
  std::size_t upper = 0, lower = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.region[i] == 0) continue;
    const bool up = p.region[i] == crack_region::upper_flank;
    ASSERT_TRUE(up || p.region[i] == crack_region::lower_flank);
    ++(up ? upper : lower);
    if (up) {
      EXPECT_GT(p.pz[i], b.crack.plane_z_m);
    } else {
      EXPECT_LE(p.pz[i], b.crack.plane_z_m);
    }
    // A flank particle is bonded across the plane, so within a bond length of it and of the crack.
    EXPECT_LT(std::abs(p.pz[i] - b.crack.plane_z_m), 1.4 * d);
    EXPECT_LT(p.px[i], b.crack.depth_m + 1.4 * d);
    EXPECT_GT(p.py[i], b.crack.y_lo_m - 1.4 * d);
    EXPECT_LT(p.py[i], b.crack.y_hi_m + 1.4 * d);
    EXPECT_TRUE(p.tag[i] & tag::free_surface) << i;
  }
  // About one particle layer on each side: the crack area over a particle's cross-section.
  const double layer = b.crack.area_m2() / (d * d);
  EXPECT_GT(upper, 0.4 * layer);
  EXPECT_GT(lower, 0.4 * layer);
  EXPECT_LT(upper, 2.5 * layer);
  EXPECT_LT(lower, 2.5 * layer);
}

/// Largest x at which a removed beam crossed the plane: the crack tip of the cut.
double tip_of_cut_m(const Built& b) {
  const ParticleStore& p = b.box.particles;
  double tip = 0;
  for (std::size_t k = 0; k < b.box.beams.size(); ++k) {
    const Vec3 a = p.position(b.box.beams.i[k]), c = p.position(b.box.beams.j[k]);
    if (!b.crack.cuts(a, c)) continue;
    const double t = (b.crack.plane_z_m - a.z) / (c.z - a.z);
    tip = std::max(tip, a.x + t * (c.x - a.x));
  }
  return tip;
}

TEST(CrackCube, CutDepthFollowsDepthFraction) {
  const double d = kD_mm * 1e-3, edge = 1e-3;
  const Built shallow(crack_scene(0.3, 0.6)), deep(crack_scene(0.7, 0.6));
  for (const auto& [b, f] : {std::pair<const Built&, double>{shallow, 0.3}, {deep, 0.7}}) {
    EXPECT_NEAR(b.crack.depth_m, f * edge, 1e-15);
    const double tip = tip_of_cut_m(b);
    EXPECT_LT(tip, f * edge);
    EXPECT_GT(tip, f * edge - 0.5 * d) << f;  // beams cross the plane every fraction of d
  }
  // Same seed, same packing: the deep cut is the shallow one plus exactly the beams crossing
  // the plane between the two tips (the mouth face's thinner packing makes a plain ratio of
  // counts a poor measure of depth).
  const ParticleStore& p = deep.box.particles;
  std::size_t between = 0;
  for (std::size_t k = 0; k < deep.box.beams.size(); ++k) {
    const Vec3 a = p.position(deep.box.beams.i[k]), c = p.position(deep.box.beams.j[k]);
    if (!deep.crack.cuts(a, c)) continue;
    const double t = (deep.crack.plane_z_m - a.z) / (c.z - a.z);
    between += a.x + t * (c.x - a.x) >= 0.3 * edge;
  }
  const std::size_t removed_shallow = shallow.box.beams.size() - shallow.cracked.beams.size();
  const std::size_t removed_deep = deep.box.beams.size() - deep.cracked.beams.size();
  EXPECT_EQ(removed_deep, removed_shallow + between);
  EXPECT_GT(between, removed_shallow);  // 0.4 of the edge against 0.3, away from the mouth
}

TEST(CrackCube, WidthIsCentredAcrossTheFront) {
  const CrackGeometry c = *parse_scene(crack_scene(0.5, 0.6)).crack;
  EXPECT_NEAR(c.y_lo_m, 0.2e-3, 1e-15);
  EXPECT_NEAR(c.y_hi_m, 0.8e-3, 1e-15);
  EXPECT_NEAR(c.plane_z_m, 0.5e-3, 1e-15);
  EXPECT_NEAR(c.area_m2(), 0.5e-3 * 0.6e-3, 1e-20);
  // A point of the plane inside the crack is cut; just outside its width or depth it is not.
  const auto seg = [](double x, double y) {
    return std::pair{Vec3{x, y, 0.45e-3}, Vec3{x, y, 0.55e-3}};
  };
  for (const auto& [x, y, in] : {std::tuple{0.1e-3, 0.5e-3, true}, std::tuple{0.49e-3, 0.21e-3, true},
                                 std::tuple{0.51e-3, 0.5e-3, false}, std::tuple{0.2e-3, 0.19e-3, false},
                                 std::tuple{0.2e-3, 0.81e-3, false}}) {
    const auto [a, b] = seg(x, y);
    EXPECT_EQ(c.cuts(a, b), in) << x << " " << y;
    EXPECT_EQ(c.cuts(b, a), in) << x << " " << y;
  }
  EXPECT_FALSE(c.cuts({0.1e-3, 0.5e-3, 0.4e-3}, {0.1e-3, 0.5e-3, 0.45e-3}));  // same side
}

TEST(CrackCube, OneNumberSizeIsACube) {
  json scene = crack_scene();
  const Domain one = parse_scene(scene).domain;
  scene["size_mm"] = {1.0, 1.0, 1.0};
  const Domain three = parse_scene(scene).domain;
  EXPECT_EQ(one.size_m.x, three.size_m.x);
  EXPECT_EQ(one.size_m.y, three.size_m.y);
  EXPECT_EQ(one.size_m.z, three.size_m.z);
  EXPECT_EQ(one.size_m.x, 1e-3);
  // A box takes one number too.
  json box = validate_job({{"scene", {{"kind", "box"}, {"size_mm", 2.5}}}})["scene"];
  EXPECT_EQ(parse_scene(box).domain.size_m.y, 2.5e-3);
}

TEST(CrackCube, WidthWiderThanTheCubeIsRefused) {
  try {
    parse_scene(crack_scene(0.5, 1.5));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/scene/crack/width_mm");
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(parse_scene(crack_scene(0.5, 1.0)));  // a through-width crack
}

}  // namespace
}  // namespace brisance
