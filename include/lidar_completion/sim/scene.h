#pragma once
/// Street scenes for the simulator: ground, cars from the mesh library, poles and walls; and the
/// per-object view of a sweep as PCN's KITTI extraction makes it (the points inside each box).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/sim/lidar.h"
#include "lidar_completion/sim/mesh_library.h"
#include "lidar_completion/sim/visible_surface.h"

namespace lidar_completion {

struct SceneObject {
  int track_id = -1;
  std::string object_class;  ///< car | van | pickup | suv
  const LibraryMesh* mesh = nullptr;
  OrientedBox box;          ///< sensor frame
  std::int32_t label = -1;  ///< RayScene label of its triangles
};

struct SceneConfig {
  std::size_t min_cars = 3, max_cars = 10;
  double min_distance = 4.0, max_distance = 40.0;  ///< car centres, metres from the sensor
  std::size_t poles = 6, walls = 2;
  double clearance = 0.5;  ///< metres kept free between cars
  void validate() const;
};

class StreetScene {
 public:
  /// An empty scene: ground plane at z = -mount_height.
  explicit StreetScene(double mount_height = 1.73);

  /// Adds a car whose box is given in the sensor frame: its centre, yaw and the mesh's size
  /// (the box's own length/width/height are replaced by the mesh's).
  const SceneObject& addCar(const LibraryMesh& mesh, double x, double y, double yaw, int track_id);
  void addPole(double x, double y, double radius = 0.08, double height = 4.0);
  void addWall(double x, double y, double yaw, double length, double height = 2.5,
               double thickness = 0.3);
  /// A hedge: `length` along yaw, of 0.4 m sections whose height and depth vary by up to 15%
  /// (reproducible for `seed`), so its top and face are uneven as a clipped hedge's are.
  void addHedge(double x, double y, double yaw, double length, double height, double depth,
                std::uint64_t seed);
  /// A standing pedestrian: legs (two 0.15 m columns) under a 0.45 x 0.3 m torso and head.
  void addPedestrian(double x, double y, double yaw, double height = 1.75);
  /// Whether a car box at (x, y) of the given mesh would overlap a car already placed.
  bool collides(const LibraryMesh& mesh, double x, double y, double clearance) const;

  /// Random cars (from `meshes`), poles and walls, reproducible for a seed.
  static std::unique_ptr<StreetScene> random(const std::vector<const LibraryMesh*>& meshes,
                                             const SceneConfig& config, double mount_height,
                                             std::uint64_t seed);

  /// The ray-casting scene (built on first use, after which nothing can be added).
  const RayScene& rays();
  const std::vector<SceneObject>& objects() const { return objects_; }

 private:
  double ground_z_;
  std::unique_ptr<RayScene> rays_;
  bool committed_ = false;
  std::vector<SceneObject> objects_;
};

/// What the sensor saw of one object.
struct ObjectObservation {
  const SceneObject* object = nullptr;
  BoxCorners corners;              ///< sensor frame, KITTI / PCN corner order
  PointCloud partial_sensor;       ///< points inside the box, sensor frame
  PointCloud partial_canonical;    ///< the same in the canonical frame
  std::vector<float> intensity;    ///< per partial point
  std::size_t hits_on_object = 0;  ///< returns from the object's own surface
  double distance = 0;             ///< box centre to sensor, metres (xy)
};

/// One observation per scene object (objects without points included, with empty clouds).
std::vector<ObjectObservation> observe(const Sweep& sweep, const std::vector<SceneObject>& objects);

/// The complete cloud of an object: `count` points uniform by area on its mesh (every triangle,
/// or the visible surface: sim/visible_surface.h), in the object's canonical frame (length 1
/// along +x, up +y).
PointCloud completeCanonical(const LibraryMesh& mesh, std::size_t count, std::uint64_t seed,
                             CompleteSurface surface = CompleteSurface::kMesh);
/// The same points placed where the object stands in the sensor frame (metres).
PointCloud completeInSensorFrame(const SceneObject& object, std::size_t count, std::uint64_t seed);

}  // namespace lidar_completion
