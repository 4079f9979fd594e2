#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <btBulletCollisionCommon.h>

#include "common/format.h"

namespace helisim::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kTerrainIndex = -2;           // Bullet user index of the terrain object (boxes: 0, 1, ...)
constexpr double kContactTolerance = 1e-3;  // m, penetrations shallower than this are ignored
constexpr double kCoordLimit = 1e5;         // m
constexpr double kObjectMargin = 0.005;     // m, Bullet collision margin of the boxes (corner rounding)

const char* const kSrcWorld = "scenario (world:)";

btVector3 Bt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}
Eigen::Vector3d Eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform BtPose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond qn = q.normalized();
  return btTransform(btQuaternion(static_cast<btScalar>(qn.x()), static_cast<btScalar>(qn.y()),
                                  static_cast<btScalar>(qn.z()), static_cast<btScalar>(qn.w())),
                     Bt(p));
}

// numbers in messages: 6 significant digits ("%.6g", as an ostream writes them)
std::string Num(double v) { return common::FormatSignificant(v, 6); }
std::string Vec(const Eigen::Vector3d& v) { return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]"; }
bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }
bool Within(const Eigen::Vector3d& v, double limit) { return v.allFinite() && v.cwiseAbs().maxCoeff() <= limit; }

// Ray callback: closest hit, remembers the triangle index, optionally terrain only.
struct RayCallback : btCollisionWorld::ClosestRayResultCallback {
  RayCallback(const btVector3& from, const btVector3& to, bool terrain_only_in)
      : btCollisionWorld::ClosestRayResultCallback(from, to), terrain_only(terrain_only_in) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (!btCollisionWorld::ClosestRayResultCallback::needsCollision(proxy)) return false;
    if (!terrain_only) return true;
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    return obj->getUserIndex() == kTerrainIndex;
  }
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& r, bool normal_in_world) override {
    triangle_index = r.m_localShapeInfo ? r.m_localShapeInfo->m_triangleIndex : -1;
    return btCollisionWorld::ClosestRayResultCallback::addSingleResult(r, normal_in_world);
  }
  bool terrain_only;
  int triangle_index = -1;
};

// Contact callback: deepest penetration of the query object into anything in the world.
struct ContactCallback : btCollisionWorld::ContactResultCallback {
  explicit ContactCallback(const btCollisionObject* self_in) : self(self_in) {}
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int,
                           const btCollisionObjectWrapper* w1, int, int) override {
    const double distance = cp.getDistance();
    const btCollisionObject* other =
        w0->getCollisionObject() == self ? w1->getCollisionObject() : w0->getCollisionObject();
    const int index = other->getUserIndex();
    if (distance < -kContactTolerance && (!hit || distance < deepest || (distance == deepest && index < hit_index))) {
      hit = true;
      deepest = distance;
      hit_index = index;
    }
    return 0;
  }
  const btCollisionObject* self;
  bool hit = false;
  double deepest = 0.0;
  int hit_index = 0;
};

// Intersection parameter s of the ray o + s d with the plane n . (x - p) = 0; NaN if parallel.
double RayPlane(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& n,
                const Eigen::Vector3d& p) {
  const double nd = n.dot(d);
  if (std::abs(nd) < 1e-12) return std::numeric_limits<double>::quiet_NaN();
  return n.dot(p - o) / nd;
}

}  // namespace

bool ParseTerrainType(const std::string& name, TerrainType* type) {
  if (name == "flat")
    *type = TerrainType::kFlat;
  else if (name == "slope")
    *type = TerrainType::kSlope;
  else if (name == "height_field")
    *type = TerrainType::kHeightField;
  else if (name == "mesh")
    *type = TerrainType::kMesh;
  else
    return false;
  return true;
}

std::string TerrainTypeName(TerrainType type) {
  switch (type) {
    case TerrainType::kFlat:
      return "flat";
    case TerrainType::kSlope:
      return "slope";
    case TerrainType::kHeightField:
      return "height_field";
    case TerrainType::kMesh:
      return "mesh";
  }
  return "unknown";
}

const std::vector<FieldSpec<FlatTerrainParams>>& FlatTerrainParamSpecs() {
  using P = FlatTerrainParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"z", &P::z, "m", -1e4, 1e4, kSrcWorld, "down coordinate of the flat ground (NED)"},
  };
  return specs;
}

const std::vector<FieldSpec<HeightFieldParams>>& HeightFieldParamSpecs() {
  using P = HeightFieldParams;
  static const std::vector<FieldSpec<P>> specs = {
      {"spacing_north", &P::spacing_north, "m", 1e-3, 1e4, kSrcWorld, "grid spacing along north"},
      {"spacing_east", &P::spacing_east, "m", 1e-3, 1e4, kSrcWorld, "grid spacing along east"},
      {"origin_north", &P::origin_north, "m", -kCoordLimit, kCoordLimit, kSrcWorld, "north of grid point (0, 0)"},
      {"origin_east", &P::origin_east, "m", -kCoordLimit, kCoordLimit, kSrcWorld, "east of grid point (0, 0)"},
  };
  return specs;
}

const std::vector<FieldSpec<BoxObstacle>>& BoxObstacleSpecs() {
  using P = BoxObstacle;
  static const std::vector<FieldSpec<P>> specs = {
      {"yaw", &P::yaw, "rad", -2.0 * kPi, 2.0 * kPi, kSrcWorld, "box axes turned from NED about the down axis"},
  };
  return specs;
}

std::string ValidateWorldParams(const WorldParams& w) {
  switch (w.terrain) {
    case TerrainType::kFlat: {
      const std::string e = ValidateFields(w.flat, FlatTerrainParamSpecs());
      if (!e.empty()) return "flat." + e;
      break;
    }
    case TerrainType::kSlope: {
      const Eigen::Vector3d& n = w.slope.normal_W;
      const double len = n.norm();
      if (!Finite(n) || !(len > 0.0) || std::abs(n.z()) / len < std::cos(85.0 * kPi / 180.0)) {
        return "slope.normal = " + Vec(n) +
               ". Violated constraint: non-zero, slope angle <= 85 deg (|n_z|/|n| >= 0.0872)";
      }
      if (!Within(w.slope.point_W, kCoordLimit)) {
        return "slope.point = " + Vec(w.slope.point_W) + ". Violated constraint: |component| <= 100000";
      }
      break;
    }
    case TerrainType::kHeightField: {
      const HeightFieldParams& h = w.height_field;
      if (h.n_north < 2 || h.n_north > 4096) {
        return "height_field.n_north = " + std::to_string(h.n_north) + ". Violated constraint: 2 <= n_north <= 4096";
      }
      if (h.n_east < 2 || h.n_east > 4096) {
        return "height_field.n_east = " + std::to_string(h.n_east) + ". Violated constraint: 2 <= n_east <= 4096";
      }
      const std::string e = ValidateFields(h, HeightFieldParamSpecs());
      if (!e.empty()) return "height_field." + e;
      const std::size_t expected = static_cast<std::size_t>(h.n_north) * static_cast<std::size_t>(h.n_east);
      if (h.elevation.size() != expected) {
        return "height_field.elevation has " + std::to_string(h.elevation.size()) +
               " values. Violated constraint: n_north x n_east = " + std::to_string(expected);
      }
      for (std::size_t k = 0; k < h.elevation.size(); ++k) {
        if (!(std::abs(h.elevation[k]) <= 1e4)) {
          return "height_field.elevation[" + std::to_string(k) + "] = " + Num(h.elevation[k]) +
                 ". Violated constraint: -10000 <= elevation <= 10000";
        }
      }
      break;
    }
    case TerrainType::kMesh: {
      const TriangleMeshParams& m = w.mesh;
      if (m.vertices_W.size() < 3) {
        return "mesh.vertices has " + std::to_string(m.vertices_W.size()) +
               " vertices. Violated constraint: at least 3";
      }
      for (std::size_t k = 0; k < m.vertices_W.size(); ++k) {
        if (!Within(m.vertices_W[k], kCoordLimit)) {
          return "mesh.vertices[" + std::to_string(k) + "] = " + Vec(m.vertices_W[k]) +
                 ". Violated constraint: |component| <= 100000";
        }
      }
      if (m.indices.size() < 3 || m.indices.size() % 3 != 0) {
        return "mesh.indices has " + std::to_string(m.indices.size()) +
               " entries. Violated constraint: a positive multiple of 3";
      }
      const int nv = static_cast<int>(m.vertices_W.size());
      for (std::size_t k = 0; k < m.indices.size(); ++k) {
        if (m.indices[k] < 0 || m.indices[k] >= nv) {
          return "mesh.indices[" + std::to_string(k) + "] = " + std::to_string(m.indices[k]) +
                 ". Violated constraint: 0 <= index <= " + std::to_string(nv - 1);
        }
      }
      for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
        const Eigen::Vector3d& a = m.vertices_W[m.indices[3 * t]];
        const Eigen::Vector3d& b = m.vertices_W[m.indices[3 * t + 1]];
        const Eigen::Vector3d& c = m.vertices_W[m.indices[3 * t + 2]];
        if (!((b - a).cross(c - a).norm() > 1e-9)) {
          return "mesh triangle " + std::to_string(t) + " has zero area. Violated constraint: non-degenerate triangles";
        }
      }
      break;
    }
  }
  for (std::size_t i = 0; i < w.boxes.size(); ++i) {
    const BoxObstacle& b = w.boxes[i];
    const std::string key = "boxes[" + std::to_string(i) + "].";
    if (!Within(b.centre_W, kCoordLimit)) {
      return key + "centre = " + Vec(b.centre_W) + ". Violated constraint: |component| <= 100000";
    }
    if (!b.half_extents.allFinite() || b.half_extents.minCoeff() < 1e-3 || b.half_extents.maxCoeff() > 1e4) {
      return key + "half_extents = " + Vec(b.half_extents) + ". Violated constraint: 0.001 <= each <= 10000";
    }
    const std::string e = ValidateFields(b, BoxObstacleSpecs());
    if (!e.empty()) return key + e;
  }
  return {};
}

struct World::Impl {
  WorldParams params;

  // exact geometry, double precision
  Eigen::Vector3d plane_n = Eigen::Vector3d(0.0, 0.0, -1.0);  // up-pointing unit normal (flat/slope)
  Eigen::Vector3d plane_p = Eigen::Vector3d::Zero();
  std::vector<Eigen::Matrix3d> box_R;  // R_WBox (yaw about down)
  double mesh_z_min = 0.0, mesh_z_max = 0.0;

  // storage Bullet's shapes point into (must outlive them)
  std::vector<double> hf_data;  // down coordinates in Bullet's order [i_east][i_north]
  std::vector<int> mesh_indices;
  std::vector<btScalar> mesh_vertices;
  std::unique_ptr<btTriangleIndexVertexArray> mesh_array;

  // Bullet (declaration order = construction order; the world is destroyed first)
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  std::unique_ptr<btCollisionWorld> world;

  void AddStatic(std::unique_ptr<btCollisionShape> shape, const btTransform& pose, int index) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    obj->setWorldTransform(pose);
    obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    obj->setUserIndex(index);
    world->addCollisionObject(obj.get(), btBroadphaseProxy::StaticFilter,
                              btBroadphaseProxy::AllFilter & ~btBroadphaseProxy::StaticFilter);
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(obj));
  }

  // Height field surface at (north, east): down coordinate and up normal; false off the grid.
  bool HeightFieldAt(double north, double east, double* z, Eigen::Vector3d* n) const {
    const HeightFieldParams& h = params.height_field;
    const double u = (north - h.origin_north) / h.spacing_north;
    const double v = (east - h.origin_east) / h.spacing_east;
    if (!(u >= 0.0 && v >= 0.0 && u <= h.n_north - 1 && v <= h.n_east - 1)) return false;
    const int i = std::min(static_cast<int>(std::floor(u)), h.n_north - 2);
    const int j = std::min(static_cast<int>(std::floor(v)), h.n_east - 2);
    const double fn = u - i, fe = v - j;
    auto zd = [&](int a, int b) { return -h.elevation[static_cast<std::size_t>(a) * h.n_east + b]; };
    double dz_dn, dz_de;
    if (fn + fe <= 1.0) {
      dz_dn = (zd(i + 1, j) - zd(i, j)) / h.spacing_north;
      dz_de = (zd(i, j + 1) - zd(i, j)) / h.spacing_east;
      *z = zd(i, j) + fn * (zd(i + 1, j) - zd(i, j)) + fe * (zd(i, j + 1) - zd(i, j));
    } else {
      dz_dn = (zd(i + 1, j + 1) - zd(i, j + 1)) / h.spacing_north;
      dz_de = (zd(i + 1, j + 1) - zd(i + 1, j)) / h.spacing_east;
      *z = zd(i + 1, j + 1) + (1.0 - fn) * (zd(i, j + 1) - zd(i + 1, j + 1)) +
           (1.0 - fe) * (zd(i + 1, j) - zd(i + 1, j + 1));
    }
    *n = Eigen::Vector3d(dz_dn, dz_de, -1.0).normalized();
    return true;
  }

  // Mesh triangle t: up-pointing unit normal and one vertex.
  void MeshTriangle(int t, Eigen::Vector3d* n, Eigen::Vector3d* a) const {
    const TriangleMeshParams& m = params.mesh;
    *a = m.vertices_W[m.indices[3 * t]];
    const Eigen::Vector3d& b = m.vertices_W[m.indices[3 * t + 1]];
    const Eigen::Vector3d& c = m.vertices_W[m.indices[3 * t + 2]];
    *n = (b - *a).cross(c - *a).normalized();
    if (n->z() > 0.0) *n = -*n;
  }

  // Exact entry distance of a ray into box k (slab test); NaN if it misses; the exit distance if
  // the origin is inside.
  double RayBox(int k, const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    const BoxObstacle& b = params.boxes[k];
    const Eigen::Vector3d ol = box_R[k].transpose() * (o - b.centre_W);
    const Eigen::Vector3d dl = box_R[k].transpose() * d;
    double t_in = -std::numeric_limits<double>::infinity();
    double t_out = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (std::abs(dl[a]) < 1e-15) {
        if (std::abs(ol[a]) > b.half_extents[a]) return std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      double t1 = (-b.half_extents[a] - ol[a]) / dl[a];
      double t2 = (b.half_extents[a] - ol[a]) / dl[a];
      if (t1 > t2) std::swap(t1, t2);
      t_in = std::max(t_in, t1);
      t_out = std::min(t_out, t2);
    }
    if (t_in > t_out || t_out < 0.0) return std::numeric_limits<double>::quiet_NaN();
    return t_in >= 0.0 ? t_in : t_out;
  }

  // Is (north, east) over box k's top face?
  bool OverBox(int k, double north, double east) const {
    const BoxObstacle& b = params.boxes[k];
    const Eigen::Vector3d l =
        box_R[k].transpose() * Eigen::Vector3d(north - b.centre_W.x(), east - b.centre_W.y(), 0.0);
    return std::abs(l.x()) <= b.half_extents.x() && std::abs(l.y()) <= b.half_extents.y();
  }

  // Refines Bullet's hit at distance s_bt on object `index` (triangle `tri`) in double.
  double Refine(int index, int tri, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double s_bt) const {
    double s = std::numeric_limits<double>::quiet_NaN();
    if (index >= 0) {
      s = RayBox(index, o, d);
    } else {
      switch (params.terrain) {
        case TerrainType::kFlat:
        case TerrainType::kSlope:
          s = RayPlane(o, d, plane_n, plane_p);
          break;
        case TerrainType::kHeightField: {
          const Eigen::Vector3d hit = o + s_bt * d;
          double z;
          Eigen::Vector3d n;
          if (HeightFieldAt(hit.x(), hit.y(), &z, &n)) {
            s = RayPlane(o, d, n, Eigen::Vector3d(hit.x(), hit.y(), z));
          }
          break;
        }
        case TerrainType::kMesh: {
          const int n_tri = static_cast<int>(params.mesh.indices.size() / 3);
          if (tri >= 0 && tri < n_tri) {
            Eigen::Vector3d n, a;
            MeshTriangle(tri, &n, &a);
            s = RayPlane(o, d, n, a);
          }
          break;
        }
      }
    }
    // keep Bullet's answer if the exact one is not the same surface (an edge, a grazing ray)
    if (std::isfinite(s) && s >= 0.0 && std::abs(s - s_bt) <= 1e-3 + 1e-4 * s_bt) return s;
    return s_bt;
  }
};

World::World(const WorldParams& params) : impl_(std::make_unique<Impl>()) {
  const std::string error = ValidateWorldParams(params);
  if (!error.empty()) throw WorldError("Invalid world. " + error);
  Impl& m = *impl_;
  m.params = params;
  m.config = std::make_unique<btDefaultCollisionConfiguration>();
  m.dispatcher = std::make_unique<btCollisionDispatcher>(m.config.get());
  m.broadphase = std::make_unique<btDbvtBroadphase>();
  m.world = std::make_unique<btCollisionWorld>(m.dispatcher.get(), m.broadphase.get(), m.config.get());

  switch (params.terrain) {
    case TerrainType::kFlat:
    case TerrainType::kSlope: {
      if (params.terrain == TerrainType::kFlat) {
        m.plane_n = Eigen::Vector3d(0.0, 0.0, -1.0);
        m.plane_p = Eigen::Vector3d(0.0, 0.0, params.flat.z);
      } else {
        m.plane_n = params.slope.normal_W.normalized();
        if (m.plane_n.z() > 0.0) m.plane_n = -m.plane_n;
        m.plane_p = params.slope.point_W;
      }
      // Bullet's plane: n . x = constant, solid below (on the side opposite to n)
      auto shape = std::make_unique<btStaticPlaneShape>(Bt(m.plane_n), static_cast<btScalar>(m.plane_n.dot(m.plane_p)));
      m.AddStatic(std::move(shape), btTransform::getIdentity(), kTerrainIndex);
      break;
    }
    case TerrainType::kHeightField: {
      const HeightFieldParams& h = params.height_field;
      // Bullet's grid: x index along local x (north, width = n_north), y along local y (east);
      // data[y * width + x]; the "height" axis is z (down coordinate here).
      m.hf_data.resize(h.elevation.size());
      double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
      for (int i = 0; i < h.n_north; ++i) {
        for (int j = 0; j < h.n_east; ++j) {
          const double zd = -h.elevation[static_cast<std::size_t>(i) * h.n_east + j];
          m.hf_data[static_cast<std::size_t>(j) * h.n_north + i] = zd;
          zmin = std::min(zmin, zd);
          zmax = std::max(zmax, zd);
        }
      }
      zmin -= 1.0;  // a non-degenerate bounding box even for a flat grid
      zmax += 1.0;
      auto shape = std::make_unique<btHeightfieldTerrainShape>(
          h.n_north, h.n_east, m.hf_data.data(), static_cast<btScalar>(zmin), static_cast<btScalar>(zmax), 2, false);
      shape->setLocalScaling(
          btVector3(static_cast<btScalar>(h.spacing_north), static_cast<btScalar>(h.spacing_east), 1));
      // the shape is centred on its bounding box: vertex (i, j) sits at
      // ((i - (n-1)/2) dn, (j - (m-1)/2) de, z - (zmin + zmax)/2) in the shape's frame
      const Eigen::Vector3d centre(h.origin_north + 0.5 * (h.n_north - 1) * h.spacing_north,
                                   h.origin_east + 0.5 * (h.n_east - 1) * h.spacing_east, 0.5 * (zmin + zmax));
      btTransform pose = btTransform::getIdentity();
      pose.setOrigin(Bt(centre));
      m.AddStatic(std::move(shape), pose, kTerrainIndex);
      break;
    }
    case TerrainType::kMesh: {
      const TriangleMeshParams& mesh = params.mesh;
      m.mesh_indices = mesh.indices;
      m.mesh_vertices.reserve(3 * mesh.vertices_W.size());
      m.mesh_z_min = std::numeric_limits<double>::infinity();
      m.mesh_z_max = -m.mesh_z_min;
      for (const Eigen::Vector3d& v : mesh.vertices_W) {
        for (int a = 0; a < 3; ++a) m.mesh_vertices.push_back(static_cast<btScalar>(v[a]));
        m.mesh_z_min = std::min(m.mesh_z_min, v.z());
        m.mesh_z_max = std::max(m.mesh_z_max, v.z());
      }
      m.mesh_array = std::make_unique<btTriangleIndexVertexArray>(
          static_cast<int>(m.mesh_indices.size() / 3), m.mesh_indices.data(), static_cast<int>(3 * sizeof(int)),
          static_cast<int>(mesh.vertices_W.size()), m.mesh_vertices.data(), static_cast<int>(3 * sizeof(btScalar)));
      auto shape = std::make_unique<btBvhTriangleMeshShape>(m.mesh_array.get(), true);
      m.AddStatic(std::move(shape), btTransform::getIdentity(), kTerrainIndex);
      break;
    }
  }

  for (std::size_t k = 0; k < params.boxes.size(); ++k) {
    const BoxObstacle& b = params.boxes[k];
    m.box_R.push_back(Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix());
    auto shape = std::make_unique<btBoxShape>(Bt(b.half_extents));
    shape->setMargin(static_cast<btScalar>(std::min(kObjectMargin, 0.5 * b.half_extents.minCoeff())));
    m.AddStatic(std::move(shape), BtPose(b.centre_W, Eigen::Quaterniond(m.box_R.back())), static_cast<int>(k));
  }
}

World::~World() = default;

const WorldParams& World::params() const { return impl_->params; }

bool World::GroundBelow(double north, double east, double* z_ground_W, Eigen::Vector3d* normal_W) const {
  const Impl& m = *impl_;
  bool found = false;
  double z = 0.0;
  Eigen::Vector3d n(0.0, 0.0, -1.0);
  switch (m.params.terrain) {
    case TerrainType::kFlat:
    case TerrainType::kSlope:
      z = m.plane_p.z() -
          (m.plane_n.x() * (north - m.plane_p.x()) + m.plane_n.y() * (east - m.plane_p.y())) / m.plane_n.z();
      n = m.plane_n;
      found = true;
      break;
    case TerrainType::kHeightField:
      found = m.HeightFieldAt(north, east, &z, &n);
      break;
    case TerrainType::kMesh: {
      // vertical ray from above the mesh's highest point, terrain only, then the exact triangle
      const Eigen::Vector3d from(north, east, m.mesh_z_min - 1.0);
      const Eigen::Vector3d to(north, east, m.mesh_z_max + 1.0);
      RayCallback cb(Bt(from), Bt(to), true);
      m.world->rayTest(cb.m_rayFromWorld, cb.m_rayToWorld, cb);
      if (cb.hasHit()) {
        const double len = to.z() - from.z();
        const double s =
            m.Refine(kTerrainIndex, cb.triangle_index, from, Eigen::Vector3d::UnitZ(), cb.m_closestHitFraction * len);
        z = from.z() + s;
        const int n_tri = static_cast<int>(m.params.mesh.indices.size() / 3);
        if (cb.triangle_index >= 0 && cb.triangle_index < n_tri) {
          Eigen::Vector3d a;
          m.MeshTriangle(cb.triangle_index, &n, &a);
        } else {
          n = Eig(cb.m_hitNormalWorld).normalized();
          if (n.z() > 0.0) n = -n;
        }
        found = true;
      }
      break;
    }
  }
  // box tops (horizontal): the highest surface wins
  for (std::size_t k = 0; k < m.params.boxes.size(); ++k) {
    if (!m.OverBox(static_cast<int>(k), north, east)) continue;
    const BoxObstacle& b = m.params.boxes[k];
    const double top = b.centre_W.z() - b.half_extents.z();
    if (!found || top < z) {
      z = top;
      n = Eigen::Vector3d(0.0, 0.0, -1.0);
      found = true;
    }
  }
  if (found) {
    *z_ground_W = z;
    *normal_W = n;
  }
  return found;
}

std::optional<double> World::CastRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                                     double max_range) const {
  const double len = dir_W.norm();
  if (!(len > 0.0) || !std::isfinite(len)) {
    throw std::invalid_argument("World::CastRay: direction must be a finite non-zero vector");
  }
  if (!(max_range > 0.0) || !origin_W.allFinite()) return std::nullopt;
  const Eigen::Vector3d d = dir_W / len;
  const Eigen::Vector3d to = origin_W + max_range * d;
  RayCallback cb(Bt(origin_W), Bt(to), false);
  impl_->world->rayTest(cb.m_rayFromWorld, cb.m_rayToWorld, cb);
  if (!cb.hasHit()) return std::nullopt;
  const double s_bt = cb.m_closestHitFraction * max_range;
  const double s = impl_->Refine(cb.m_collisionObject->getUserIndex(), cb.triangle_index, origin_W, d, s_bt);
  if (s > max_range) return std::nullopt;
  return s;
}

namespace {

bool Collides(btCollisionWorld* world, const WorldParams& params, btCollisionShape* shape, const btTransform& pose,
              std::string* what) {
  btCollisionObject probe;
  probe.setCollisionShape(shape);
  probe.setWorldTransform(pose);
  ContactCallback cb(&probe);
  world->contactTest(&probe, cb);
  if (!cb.hit) return false;
  if (what) {
    if (cb.hit_index == kTerrainIndex) {
      *what = "terrain";
    } else {
      const BoxObstacle& b = params.boxes[static_cast<std::size_t>(cb.hit_index)];
      *what = b.name.empty() ? "box #" + std::to_string(cb.hit_index)
                             : "box '" + b.name + "' (#" + std::to_string(cb.hit_index) + ")";
    }
  }
  return true;
}

}  // namespace

bool World::CollidesWithObstacle(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB, double radius,
                                 std::string* what) const {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw std::invalid_argument("World::CollidesWithObstacle: radius must be positive");
  }
  btSphereShape sphere(static_cast<btScalar>(radius));
  return Collides(impl_->world.get(), impl_->params, &sphere, BtPose(p_W, q_WB), what);
}

bool World::CollidesWithObstacle(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB, const CollisionBox& body,
                                 std::string* what) const {
  if (!body.half_extents_B.allFinite() || !(body.half_extents_B.minCoeff() > 0.0)) {
    throw std::invalid_argument("World::CollidesWithObstacle: half extents must be positive");
  }
  btBoxShape box(Bt(body.half_extents_B));
  box.setMargin(static_cast<btScalar>(std::min(kObjectMargin, 0.5 * body.half_extents_B.minCoeff())));
  const Eigen::Quaterniond q = q_WB.normalized();
  return Collides(impl_->world.get(), impl_->params, &box, BtPose(p_W + q * body.centre_B, q), what);
}

}  // namespace helisim::sim
