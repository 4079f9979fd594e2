#pragma once
/// \file
/// The world the helicopter flies in: terrain and box obstacles in a Bullet collision world
/// (btCollisionWorld with btDbvtBroadphase; no Bullet dynamics). It answers the three questions
/// the rest of the simulator asks:
///   - dynamics/ (skid contact):  GroundBelow(north, east)       -> height and normal of the ground
///   - sensors/  (sonar):         CastRay(origin, dir, max_range) -> range to the first hit
///   - sim/      (crash check):   CollidesWithObstacle(pose, ...)  -> the vehicle's volume touches
///                                                                   a box or the terrain
///
/// Frames and units: the interface is in W = local NED (z down), metres, radians. Bullet works in
/// the same axes and units internally (its shapes do not care which way is up).
///
/// Precision: Debian's Bullet is single precision (btScalar = float), so Bullet alone would give
/// ranges to about 1e-7 x the coordinates. Every answer is therefore refined in double precision
/// from the exact geometry of the surface Bullet found (plane, height-field triangle, mesh
/// triangle, box face). GroundBelow, which the integrator calls 4 times per right-hand side, does
/// not cast a ray at all for flat, slope and height-field terrain: it evaluates the surface
/// directly (exact, and 10-20 times faster than a ray: 10-25 ns against 220-240 ns); for a mesh
/// it casts a vertical ray from above the mesh's highest point. Keep coordinates within about
/// 10 km of the origin.
///
/// Thread safety: GroundBelow and CastRay are const and do not modify the world;
/// CollidesWithObstacle uses Bullet's contactTest, which allocates collision algorithms from the
/// dispatcher's pools: use one World per thread (one per run).
///
/// Scenario YAML (the loader maps it onto WorldParams; all lengths m, angles rad, NED):
/// \code{.yaml}
/// world:
///   terrain: flat                 # flat | slope | height_field | mesh      (default flat)
///   flat: {z: 0.0}                # ground's down coordinate
///   slope: {normal: [0.1, 0.0, -1.0], point: [0.0, 0.0, 0.0]}
///   height_field: {n_north: 3, n_east: 2, spacing_north: 5.0, spacing_east: 5.0,
///                  origin_north: -5.0, origin_east: 0.0,
///                  elevation: [0, 0,  1, 1,  0, 2]}        # row-major: [i_north][i_east], m up
///   mesh: {vertices: [[0, 0, 0], [10, 0, -1], [0, 10, 0]], indices: [0, 1, 2]}
///   boxes:
///     - {name: hangar, centre: [20.0, 5.0, -2.0], half_extents: [4.0, 3.0, 2.0], yaw: 0.3}
/// \endcode

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics/contact.h"
#include "dynamics/param_spec.h"
#include "sensors/truth.h"

namespace helisim::sim {

/// Invalid WorldParams (the message names the field, its value and the violated constraint).
struct WorldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class TerrainType { kFlat, kSlope, kHeightField, kMesh };

/// Parses "flat", "slope", "height_field", "mesh"; false on an unknown name.
bool ParseTerrainType(const std::string& name, TerrainType* type);
std::string TerrainTypeName(TerrainType type);

/// Horizontal ground everywhere.
struct FlatTerrainParams {
  double z = 0.0;  ///< m, down coordinate of the ground (NED), range [-1e4, 1e4]
};

/// An infinite plane through `point_W` with normal `normal_W` (any length, either sign; it is
/// normalised and made to point up). Range: |normal| > 0, slope angle <= 85 deg
/// (|n_z|/|n| >= cos 85 deg); |point_W| components <= 1e5 m.
struct SlopeParams {
  Eigen::Vector3d normal_W = Eigen::Vector3d(0.0, 0.0, -1.0);  ///< -, plane normal, NED
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();           ///< m, a point on the plane, NED
};

/// A regular grid of ground elevations. Grid point (i, j) lies at
/// (north, east) = (origin_north + i spacing_north, origin_east + j spacing_east) with elevation
/// elevation[i * n_east + j] (m, up positive: the ground's down coordinate is -elevation).
/// Between grid points the surface is piecewise linear on two triangles per cell, split along the
/// diagonal from (i, j+1) to (i+1, j) (Bullet's btHeightfieldTerrainShape triangulation):
///   fn + fe <= 1:  h = h(i,j) + fn (h(i+1,j) - h(i,j)) + fe (h(i,j+1) - h(i,j))
///   otherwise:     h = h(i+1,j+1) + (1-fn)(h(i,j+1) - h(i+1,j+1)) + (1-fe)(h(i+1,j) - h(i+1,j+1))
/// with fn, fe in [0, 1] the fractions inside the cell. Outside the grid there is no ground.
struct HeightFieldParams {
  int n_north = 2;                                       ///< -, grid points along north, range [2, 4096]
  int n_east = 2;                                        ///< -, grid points along east, range [2, 4096]
  double spacing_north = 1.0;                            ///< m, range [1e-3, 1e4]
  double spacing_east = 1.0;                             ///< m, range [1e-3, 1e4]
  double origin_north = 0.0;                             ///< m, north of grid point (0, 0), range [-1e5, 1e5]
  double origin_east = 0.0;                              ///< m, east of grid point (0, 0), range [-1e5, 1e5]
  std::vector<double> elevation = {0.0, 0.0, 0.0, 0.0};  ///< m up, n_north x n_east row-major,
                                                         ///< each in [-1e4, 1e4]
};

/// A triangle mesh: vertices in W (NED, m; each component within 1e5) and 3 vertex indices per
/// triangle (each in [0, vertices - 1]); no zero-area triangle. Either winding.
struct TriangleMeshParams {
  std::vector<Eigen::Vector3d> vertices_W;
  std::vector<int> indices;
};

/// A box obstacle (a building, a mast): centre in W, half extents along its own axes, which are
/// NED turned by `yaw` about the down axis (so its top face is horizontal).
struct BoxObstacle {
  std::string name;                                        ///< used in crash messages; may be empty
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();      ///< m, NED, components within 1e5
  Eigen::Vector3d half_extents = Eigen::Vector3d::Ones();  ///< m, each in [1e-3, 1e4]
  double yaw = 0.0;                                        ///< rad, range [-2 pi, 2 pi]
};

/// Everything the world is made of. Only the block named by `terrain` is used.
struct WorldParams {
  TerrainType terrain = TerrainType::kFlat;
  FlatTerrainParams flat;
  SlopeParams slope;
  HeightFieldParams height_field;
  TriangleMeshParams mesh;
  std::vector<BoxObstacle> boxes;
};

/// FieldSpec tables of the double fields (keys = field names, ranges as documented above); the
/// vector and integer fields are checked by ValidateWorldParams.
const std::vector<FieldSpec<FlatTerrainParams>>& FlatTerrainParamSpecs();
const std::vector<FieldSpec<HeightFieldParams>>& HeightFieldParamSpecs();
const std::vector<FieldSpec<BoxObstacle>>& BoxObstacleSpecs();

/// Checks every field of the terrain block in use and of every box. Empty string when valid,
/// else the first violation, as "height_field.spacing_north = -1.000000. Violated constraint:
/// 0.001000 <= spacing_north <= 10000.000000" or "boxes[2].half_extents = ... " (key path first).
std::string ValidateWorldParams(const WorldParams& params);

/// The vehicle's collision volume for CollidesWithObstacle: a box fixed to the body. The default
/// encloses the X-Cell's rotor disc (radius 0.775 m, 0.235 m above the c.g.) and tail
/// (1.04 m behind) and ends 0.10 m above the skid bottom (skid_height 0.20 m), so a vehicle
/// resting on its skids on any plane does not touch the ground with it, while a rotor or tail
/// strike on rising terrain does.
struct CollisionBox {
  Eigen::Vector3d centre_B = Eigen::Vector3d(-0.125, 0.0, -0.075);      ///< m, FRD from the c.g.
  Eigen::Vector3d half_extents_B = Eigen::Vector3d(0.925, 0.8, 0.175);  ///< m, along body axes
};

class World : public dynamics::Terrain, public sensors::RangeFinderWorld {
 public:
  /// Builds the Bullet world. Throws WorldError if ValidateWorldParams fails.
  explicit World(const WorldParams& params);
  ~World() override;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Highest ground surface (terrain or a box's top face) at horizontal point (north, east): its
  /// down coordinate and up-pointing unit normal. False where there is none (off a height field
  /// or a mesh and off every box). Exact in double precision (see the file comment).
  bool GroundBelow(double north, double east, double* z_ground_W, Eigen::Vector3d* normal_W) const override;

  /// Range (m) from origin_W along dir_W (normalised here; must be non-zero) to the first surface
  /// of the terrain or a box within max_range; nullopt if none, or if max_range <= 0. Bullet's
  /// rayTest (closest hit) refined in double precision on the surface hit. A ray starting inside
  /// a box reports that box's exit or nothing (not meaningful for a sonar).
  std::optional<double> CastRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                                double max_range) const override;

  /// True if a sphere of `radius` (m, > 0) centred at p_W penetrates a box or the terrain; writes
  /// the name of what it hit ("box 'hangar' (#0)", "box #1" if unnamed, "terrain") into `what` (may be null).
  /// q_WB is unused by a sphere; it is in the signature for symmetry with the box overload.
  /// Against the terrain a sphere around the c.g. also touches the ground when the vehicle rests
  /// on its skids if radius > skid_height: prefer the CollisionBox overload for crash checks.
  bool CollidesWithObstacle(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB, double radius,
                            std::string* what) const;

  /// The same with the vehicle's CollisionBox at pose (p_W, q_WB). Penetrations shallower than
  /// 1 mm are ignored (Bullet's contact tolerance). Deepest contact named when several.
  bool CollidesWithObstacle(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB, const CollisionBox& body,
                            std::string* what) const;

  const WorldParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace helisim::sim
