#include "sim/world.h"

#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "dynamics/contact.h"

namespace helisim::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kExact = 1e-9;  // m: answers are refined in double precision

// Deterministic uniform numbers in [lo, hi) for query points (no global RNG).
struct Lcg {
  std::uint64_t s = 12345;
  double Uniform(double lo, double hi) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(s >> 11) / 9007199254740992.0;
  }
};

double Ground(const World& w, double n, double e, Eigen::Vector3d* normal = nullptr) {
  double z = std::nan("");
  Eigen::Vector3d nn;
  EXPECT_TRUE(w.GroundBelow(n, e, &z, &nn)) << "no ground at " << n << ", " << e;
  if (normal) *normal = nn;
  return z;
}

TEST(WorldTest, FlatGroundBelowAndRays) {
  WorldParams p;
  p.flat.z = 0.7;
  const World w(p);
  Eigen::Vector3d n;
  EXPECT_NEAR(Ground(w, 0.0, 0.0, &n), 0.7, kExact);
  EXPECT_NEAR((n - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(Ground(w, 1234.5, -987.0), 0.7, kExact);

  // straight down from 3.3 m above the ground
  const Eigen::Vector3d o(5.0, -2.0, 0.7 - 3.3);
  auto r = w.CastRay(o, Eigen::Vector3d(0, 0, 1), 10.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 3.3, kExact);
  // slanted 30 deg off vertical (direction not normalised on purpose): 3.3 / cos 30
  r = w.CastRay(o, 2.0 * Eigen::Vector3d(std::sin(kPi / 6), 0, std::cos(kPi / 6)), 10.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 3.3 / std::cos(kPi / 6), kExact);
  // out of range, and looking up
  EXPECT_FALSE(w.CastRay(o, Eigen::Vector3d(0, 0, 1), 3.2).has_value());
  EXPECT_TRUE(w.CastRay(o, Eigen::Vector3d(0, 0, 1), 3.4).has_value());
  EXPECT_FALSE(w.CastRay(o, Eigen::Vector3d(0, 0, -1), 100.0).has_value());
  EXPECT_FALSE(w.CastRay(o, Eigen::Vector3d(1, 0, 0), 100.0).has_value());
  EXPECT_FALSE(w.CastRay(o, Eigen::Vector3d(0, 0, 1), 0.0).has_value());
  EXPECT_THROW(w.CastRay(o, Eigen::Vector3d::Zero(), 1.0), std::invalid_argument);
}

TEST(WorldTest, SlopeMatchesAnalyticPlane) {
  WorldParams p;
  p.terrain = TerrainType::kSlope;
  // 20 deg, falling toward the south-west direction; normal given pointing down (flipped inside)
  const double theta = 20.0 * kPi / 180.0, az = 0.6;
  const Eigen::Vector3d n_up(-std::sin(theta) * std::cos(az), -std::sin(theta) * std::sin(az), -std::cos(theta));
  p.slope.normal_W = -3.0 * n_up;
  p.slope.point_W = Eigen::Vector3d(10.0, -5.0, -2.0);
  const World w(p);
  Lcg rng;
  for (int k = 0; k < 200; ++k) {
    const double north = rng.Uniform(-300, 300), east = rng.Uniform(-300, 300);
    const double z_exact = p.slope.point_W.z() - (n_up.x() * (north - 10.0) + n_up.y() * (east + 5.0)) / n_up.z();
    Eigen::Vector3d n;
    EXPECT_NEAR(Ground(w, north, east, &n), z_exact, kExact);
    EXPECT_NEAR((n - n_up).norm(), 0.0, 1e-12);
    // a sonar 0.5 .. 8 m above the ground, looking along a tilted body axis
    const Eigen::Vector3d o(north, east, z_exact - rng.Uniform(0.5, 8.0));
    const Eigen::Vector3d d = Eigen::Vector3d(rng.Uniform(-0.4, 0.4), rng.Uniform(-0.4, 0.4), 1.0).normalized();
    const double s_exact = n_up.dot(p.slope.point_W - o) / n_up.dot(d);
    const auto r = w.CastRay(o, d, 20.0);
    ASSERT_TRUE(r.has_value());
    EXPECT_NEAR(*r, s_exact, kExact);
    EXPECT_FALSE(w.CastRay(o, d, s_exact - 1e-6).has_value());
  }
}

WorldParams FlatWithBox() {
  WorldParams p;
  BoxObstacle b;
  b.name = "hangar";
  b.centre_W = Eigen::Vector3d(10.0, 0.0, -1.5);
  b.half_extents = Eigen::Vector3d(2.0, 1.0, 1.5);
  b.yaw = 0.5;
  p.boxes.push_back(b);
  BoxObstacle mast;  // unnamed, tall and thin
  mast.centre_W = Eigen::Vector3d(-20.0, 5.0, -10.0);
  mast.half_extents = Eigen::Vector3d(0.2, 0.2, 10.0);
  p.boxes.push_back(mast);
  return p;
}

TEST(WorldTest, BoxTopIsGroundAndRaysHitItsFaces) {
  const World w(FlatWithBox());
  Eigen::Vector3d n;
  // over the box (inside its rotated footprint): the top face at z = -3
  EXPECT_NEAR(Ground(w, 10.0, 0.0, &n), -3.0, kExact);
  EXPECT_NEAR((n - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-15);
  const Eigen::Vector3d ax(std::cos(0.5), std::sin(0.5), 0.0), ay(-std::sin(0.5), std::cos(0.5), 0.0);
  const Eigen::Vector3d inside = Eigen::Vector3d(10, 0, 0) + 1.95 * ax + 0.95 * ay;
  const Eigen::Vector3d outside = Eigen::Vector3d(10, 0, 0) + 2.05 * ax;
  EXPECT_NEAR(Ground(w, inside.x(), inside.y()), -3.0, kExact);
  EXPECT_NEAR(Ground(w, outside.x(), outside.y()), 0.0, kExact);  // beside it: the ground
  // the same from the sonar
  auto r = w.CastRay(Eigen::Vector3d(10.0, 0.0, -10.0), Eigen::Vector3d(0, 0, 1), 20.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 7.0, kExact);
  r = w.CastRay(Eigen::Vector3d(inside.x(), inside.y(), -4.0), Eigen::Vector3d(0, 0, 1), 20.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 1.0, kExact);
  r = w.CastRay(Eigen::Vector3d(outside.x(), outside.y(), -4.0), Eigen::Vector3d(0, 0, 1), 20.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 4.0, kExact);
  // horizontally at the side face along the box's x axis: 10 m from the centre -> 8 m
  const Eigen::Vector3d o = Eigen::Vector3d(10.0, 0.0, -1.5) - 10.0 * ax;
  r = w.CastRay(o, ax, 20.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 8.0, kExact);
  EXPECT_FALSE(w.CastRay(o, ax, 7.99).has_value());
  // the mast stands 20 m tall
  EXPECT_NEAR(Ground(w, -20.1, 5.1), -20.0, kExact);
}

HeightFieldParams KnownGrid() {
  // 3 x 4 points, 2 m north, 3 m east, origin (-2, 1); elevations (m up) row-major [i_north][i_east]
  HeightFieldParams h;
  h.n_north = 3;
  h.n_east = 4;
  h.spacing_north = 2.0;
  h.spacing_east = 3.0;
  h.origin_north = -2.0;
  h.origin_east = 1.0;
  h.elevation = {0.0, 1.0, 4.0, 2.0, 3.0, -1.0, 0.5, 5.0, 1.0, 2.0, 6.0, 0.0};
  return h;
}

TEST(WorldTest, HeightFieldInterpolatesKnownGrid) {
  WorldParams p;
  p.terrain = TerrainType::kHeightField;
  p.height_field = KnownGrid();
  const World w(p);
  const HeightFieldParams& h = p.height_field;
  auto elev = [&](int i, int j) { return h.elevation[static_cast<std::size_t>(i) * h.n_east + j]; };
  // at every grid point the elevation itself
  for (int i = 0; i < h.n_north; ++i) {
    for (int j = 0; j < h.n_east; ++j) {
      EXPECT_NEAR(Ground(w, -2.0 + 2.0 * i, 1.0 + 3.0 * j), -elev(i, j), kExact) << i << "," << j;
    }
  }
  // cell (1, 1): corners h(1,1) = -1, h(2,1) = 2, h(1,2) = 0.5, h(2,2) = 6
  // lower triangle at fractions (0.25, 0.5): -1 + 0.25 (2 + 1) + 0.5 (0.5 + 1) = 0.5
  Eigen::Vector3d n;
  EXPECT_NEAR(Ground(w, 0.0 + 0.25 * 2.0, 4.0 + 0.5 * 3.0, &n), -0.5, kExact);
  // its normal: dz/dn = -(2 + 1)/2, dz/de = -(0.5 + 1)/3 -> up normal ~ (dz/dn, dz/de, -1)
  EXPECT_NEAR((n - Eigen::Vector3d(-1.5, -0.5, -1.0).normalized()).norm(), 0.0, 1e-12);
  // upper triangle at (0.75, 0.5): 6 + 0.25 (0.5 - 6) + 0.5 (2 - 6) = 2.625
  EXPECT_NEAR(Ground(w, 0.0 + 0.75 * 2.0, 4.0 + 0.5 * 3.0), -2.625, kExact);
  // on the diagonal both agree: (0.5, 0.5): 0.5 (2 + 0.5) = 1.25
  EXPECT_NEAR(Ground(w, 1.0, 5.5), -1.25, kExact);
  // off the grid: no ground
  double z;
  EXPECT_FALSE(w.GroundBelow(-2.01, 2.0, &z, &n));
  EXPECT_FALSE(w.GroundBelow(0.0, 10.01, &z, &n));
  EXPECT_FALSE(w.CastRay(Eigen::Vector3d(-3, 2, -10), Eigen::Vector3d(0, 0, 1), 50).has_value());

  // Bullet's own surface (the sonar ray) is the same triangulation: compare at random points.
  // A wrong diagonal would differ by metres here.
  Lcg rng;
  for (int k = 0; k < 300; ++k) {
    const double north = rng.Uniform(-1.99, 1.99), east = rng.Uniform(1.01, 9.99);
    const double zg = Ground(w, north, east);
    const auto r = w.CastRay(Eigen::Vector3d(north, east, -20.0), Eigen::Vector3d(0, 0, 1), 40.0);
    ASSERT_TRUE(r.has_value());
    EXPECT_NEAR(-20.0 + *r, zg, kExact) << north << ", " << east;
  }
}

TEST(WorldTest, PlanarHeightFieldIsThatPlane) {
  WorldParams p;
  p.terrain = TerrainType::kHeightField;
  HeightFieldParams& h = p.height_field;
  h.n_north = 21;
  h.n_east = 11;
  h.spacing_north = 5.0;
  h.spacing_east = 7.5;
  h.origin_north = -50.0;
  h.origin_east = -40.0;
  h.elevation.clear();
  auto plane = [](double n, double e) { return 0.1 * n - 0.05 * e + 3.0; };
  for (int i = 0; i < h.n_north; ++i)
    for (int j = 0; j < h.n_east; ++j) h.elevation.push_back(plane(-50.0 + 5.0 * i, -40.0 + 7.5 * j));
  const World w(p);
  Lcg rng;
  for (int k = 0; k < 100; ++k) {
    const double north = rng.Uniform(-50, 50), east = rng.Uniform(-40, 35);
    Eigen::Vector3d n;
    EXPECT_NEAR(Ground(w, north, east, &n), -plane(north, east), 1e-9);
    // elevation rises toward north and west: the up normal leans south and east
    EXPECT_NEAR((n - Eigen::Vector3d(-0.1, 0.05, -1.0).normalized()).norm(), 0.0, 1e-12);
  }
}

TEST(WorldTest, TriangleMeshGroundAndRays) {
  WorldParams p;
  p.terrain = TerrainType::kMesh;
  // a 40 m x 40 m quad in two triangles on the plane z = -0.1 n (rises toward north), plus a
  // separate raised triangle (a ramp) lying above part of it
  p.mesh.vertices_W = {{-20, -20, 2}, {20, -20, -2}, {20, 20, -2}, {-20, 20, 2}, {0, 0, -5}, {10, 0, -5}, {0, 10, -5}};
  p.mesh.indices = {0, 1, 2, 0, 2, 3, 4, 5, 6};
  const World w(p);
  Lcg rng;
  for (int k = 0; k < 100; ++k) {
    const double north = rng.Uniform(-19.9, 19.9), east = rng.Uniform(-19.9, 19.9);
    const bool on_ramp = north > 0 && east > 0 && north + east < 10;
    Eigen::Vector3d n;
    const double z = Ground(w, north, east, &n);
    if (on_ramp) {
      EXPECT_NEAR(z, -5.0, kExact);
      EXPECT_NEAR((n - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
    } else {
      EXPECT_NEAR(z, -0.1 * north, kExact);
      EXPECT_NEAR((n - Eigen::Vector3d(-0.1, 0, -1).normalized()).norm(), 0.0, 1e-12);  // leans south
    }
    const auto r = w.CastRay(Eigen::Vector3d(north, east, -30.0), Eigen::Vector3d(0, 0, 1), 60.0);
    ASSERT_TRUE(r.has_value());
    EXPECT_NEAR(-30.0 + *r, z, kExact);
  }
  double z;
  Eigen::Vector3d n;
  EXPECT_FALSE(w.GroundBelow(25.0, 0.0, &z, &n));  // off the mesh
}

TEST(WorldTest, SphereCollidesWithBoxOnlyWhenOverlapping) {
  const World w(FlatWithBox());
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d ax(std::cos(0.5), std::sin(0.5), 0.0);
  const Eigen::Vector3d centre(10.0, 0.0, -1.5);
  std::string what;
  // sphere of 0.5 m beside the +x face (at 2 m from the centre): overlapping by 5 cm / clear by 5 cm
  EXPECT_TRUE(w.CollidesWithObstacle(centre + (2.45) * ax, q, 0.5, &what));
  EXPECT_EQ(what, "box 'hangar' (#0)");
  what.clear();
  EXPECT_FALSE(w.CollidesWithObstacle(centre + (2.55) * ax, q, 0.5, &what));
  EXPECT_EQ(what, "");
  // above the top face (z = -3)
  EXPECT_TRUE(w.CollidesWithObstacle(Eigen::Vector3d(10, 0, -3.45), q, 0.5, nullptr));
  EXPECT_FALSE(w.CollidesWithObstacle(Eigen::Vector3d(10, 0, -3.55), q, 0.5, nullptr));
  // the unnamed mast
  EXPECT_TRUE(w.CollidesWithObstacle(Eigen::Vector3d(-20.0, 5.6, -8.0), q, 0.5, &what));
  EXPECT_EQ(what, "box #1");
  // the ground
  EXPECT_TRUE(w.CollidesWithObstacle(Eigen::Vector3d(0, 0, -0.45), q, 0.5, &what));
  EXPECT_EQ(what, "terrain");
  EXPECT_FALSE(w.CollidesWithObstacle(Eigen::Vector3d(0, 0, -0.55), q, 0.5, nullptr));
  EXPECT_THROW(w.CollidesWithObstacle(Eigen::Vector3d::Zero(), q, 0.0, nullptr), std::invalid_argument);
}

TEST(WorldTest, VehicleBoxRestingOnSkidsIsClearButStrikesRisingTerrain) {
  const CollisionBox body;
  const double skid_height = 0.20;
  std::string what;
  // on a 20 deg slope, sitting on its skids (c.g. skid_height above the plane along the normal)
  WorldParams p;
  p.terrain = TerrainType::kSlope;
  const double theta = 20.0 * kPi / 180.0;
  const Eigen::Vector3d n_up(-std::sin(theta), 0.0, -std::cos(theta));
  p.slope.normal_W = n_up;
  const World slope(p);
  const Eigen::Quaterniond q_slope(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()));
  EXPECT_FALSE(slope.CollidesWithObstacle(n_up * (skid_height - 0.005), q_slope, body, &what)) << what;
  // the same vehicle level on that slope: its nose-side (uphill) box end digs in
  EXPECT_TRUE(slope.CollidesWithObstacle(n_up * skid_height, Eigen::Quaterniond::Identity(), body, &what));
  EXPECT_EQ(what, "terrain");

  // beside the hangar: clear 10 cm from its side, colliding 10 cm into it
  const World flat(FlatWithBox());
  const Eigen::Vector3d ax(std::cos(0.5), std::sin(0.5), 0.0);
  const Eigen::Quaterniond q_yaw(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  // nose toward the box: the box's front end is at centre_B.x + half_x = 0.8 m ahead of the c.g.
  const Eigen::Vector3d face = Eigen::Vector3d(10.0, 0.0, 0.0) - 2.0 * ax;
  const Eigen::Vector3d cg_clear = face - (0.8 + 0.1) * ax + Eigen::Vector3d(0, 0, -skid_height);
  const Eigen::Vector3d cg_hit = face - (0.8 - 0.1) * ax + Eigen::Vector3d(0, 0, -skid_height);
  EXPECT_FALSE(flat.CollidesWithObstacle(cg_clear, q_yaw, body, &what)) << what;
  EXPECT_TRUE(flat.CollidesWithObstacle(cg_hit, q_yaw, body, &what));
  EXPECT_EQ(what, "box 'hangar' (#0)");
  // landed on the hangar's roof: clear
  EXPECT_FALSE(flat.CollidesWithObstacle(Eigen::Vector3d(10.0, 0.0, -3.0 - skid_height), q_yaw, body, &what)) << what;

  // a 1 m step in a height field (ground rises from 0 at east 0 to 1 m at east 0.5): hovering
  // 1 cm above the flat part, nose east, the box strikes the step before the skids reach it
  WorldParams hp;
  hp.terrain = TerrainType::kHeightField;
  HeightFieldParams& h = hp.height_field;
  h.n_north = 2;
  h.n_east = 8;
  h.spacing_north = 20.0;
  h.spacing_east = 0.5;
  h.origin_north = -10.0;
  h.origin_east = -3.0;
  h.elevation = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1};
  const World step(hp);
  const Eigen::Quaterniond q_east(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  // box front end at east -1.5 + 0.8 = -0.7: over flat ground
  EXPECT_FALSE(step.CollidesWithObstacle(Eigen::Vector3d(0.0, -1.5, -skid_height - 0.01), q_east, body, &what)) << what;
  // box front end at east 0.2, where the ground is 0.4 m up; the skids (east <= -0.4) are clear
  EXPECT_TRUE(step.CollidesWithObstacle(Eigen::Vector3d(0.0, -0.6, -skid_height - 0.01), q_east, body, &what));
  EXPECT_EQ(what, "terrain");
}

TEST(WorldTest, SkidContactRestsOnTheHangarRoof) {
  // the world as the skid model's Terrain: static equilibrium on the box top
  const World w(FlatWithBox());
  const dynamics::SkidParams s;
  const double m = 8.2, g = 9.80665;
  dynamics::State x = dynamics::State::Zero();
  x[dynamics::kQw] = 1.0;
  x[dynamics::kPosN] = 10.0;
  x[dynamics::kPosD] = -3.0 - s.skid_height + m * g / (4.0 * s.stiffness);
  const dynamics::ContactResult c = dynamics::SkidContact(x, s, w);
  EXPECT_EQ(c.points_in_contact, 4);
  EXPECT_NEAR(c.force_B.z(), -m * g, 1e-9);
  EXPECT_NEAR(dynamics::LowestSkidClearance(x, s, w), -m * g / (4.0 * s.stiffness), 1e-12);
}

TEST(WorldTest, Deterministic) {
  WorldParams p = FlatWithBox();
  p.terrain = TerrainType::kHeightField;
  p.height_field = KnownGrid();
  p.boxes[0].centre_W = Eigen::Vector3d(0.0, 5.0, -5.0);
  p.boxes[0].half_extents = Eigen::Vector3d(0.5, 0.5, 1.0);
  const World a(p), b(p);
  Lcg rng;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d o(rng.Uniform(-2, 2), rng.Uniform(1, 10), rng.Uniform(-10, -6));
    const Eigen::Vector3d d(rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3), 1.0);
    const auto ra = a.CastRay(o, d, 15.0), rb = b.CastRay(o, d, 15.0), ra2 = a.CastRay(o, d, 15.0);
    ASSERT_EQ(ra.has_value(), rb.has_value());
    ASSERT_EQ(ra.has_value(), ra2.has_value());
    if (ra) {
      EXPECT_EQ(*ra, *rb);
      EXPECT_EQ(*ra, *ra2);
    }
    double za = 0, zb = 0;
    Eigen::Vector3d na, nb;
    ASSERT_EQ(a.GroundBelow(o.x(), o.y(), &za, &na), b.GroundBelow(o.x(), o.y(), &zb, &nb));
    EXPECT_EQ(za, zb);
    EXPECT_EQ(na, nb);
    std::string wa, wb;
    const Eigen::Vector3d pc(o.x(), o.y(), rng.Uniform(-7, 1));
    EXPECT_EQ(a.CollidesWithObstacle(pc, Eigen::Quaterniond::Identity(), 0.6, &wa),
              b.CollidesWithObstacle(pc, Eigen::Quaterniond::Identity(), 0.6, &wb));
    EXPECT_EQ(wa, wb);
  }
}

TEST(WorldTest, InvalidParamsNameTheField) {
  WorldParams p;
  p.terrain = TerrainType::kHeightField;
  p.height_field.spacing_north = -1.0;
  EXPECT_NE(ValidateWorldParams(p).find("height_field.spacing_north = -1"), std::string::npos);
  EXPECT_THROW(World{p}, WorldError);
  p.height_field = KnownGrid();
  p.height_field.elevation.pop_back();
  EXPECT_NE(ValidateWorldParams(p).find("height_field.elevation has 11 values"), std::string::npos);
  p = WorldParams();
  p.terrain = TerrainType::kSlope;
  p.slope.normal_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_NE(ValidateWorldParams(p).find("slope.normal"), std::string::npos);
  p = WorldParams();
  p.terrain = TerrainType::kMesh;
  p.mesh.vertices_W = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  p.mesh.indices = {0, 1, 3};
  EXPECT_NE(ValidateWorldParams(p).find("mesh.indices[2] = 3"), std::string::npos);
  p.mesh.indices = {0, 1, 1};
  EXPECT_NE(ValidateWorldParams(p).find("zero area"), std::string::npos);
  p = FlatWithBox();
  p.boxes[1].half_extents.z() = 0.0;
  EXPECT_NE(ValidateWorldParams(p).find("boxes[1].half_extents"), std::string::npos);
  p = FlatWithBox();
  EXPECT_EQ(ValidateWorldParams(p), "");
  TerrainType t;
  EXPECT_TRUE(ParseTerrainType("height_field", &t));
  EXPECT_EQ(t, TerrainType::kHeightField);
  EXPECT_EQ(TerrainTypeName(t), "height_field");
  EXPECT_FALSE(ParseTerrainType("Flat", &t));
}

}  // namespace
}  // namespace helisim::sim
