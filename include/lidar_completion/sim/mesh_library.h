#pragma once
/// The car mesh library: the reviewed list of config/meshes.yaml, fetched from Debian packages
/// into a cache outside the repository, loaded, deduplicated and put into the object frame.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "lidar_completion/core/canonical_frame.h"
#include "lidar_completion/sim/mesh.h"

namespace lidar_completion {

struct MeshSource {
  std::string name, package, licence, root;
  std::string up = "+y";  ///< the mesh's up axis
  double scale = 1.0;     ///< metres per mesh unit
  /// Whether the front of the vehicle is at the negative end of its length axis in the file.
  bool front_negative = false;
  /// A zip archive under `root` (e.g. a Sweet Home 3D catalogue, .sh3f) that holds the meshes:
  /// entries' `file` paths are then members of it, extracted (with their folder) into the cache.
  std::string archive;
  /// Not in the default selection (MeshLibraryConfig::sources empty): only loaded when named, or
  /// with the source "all". Keeps the default data set and MMD bank what they were before the
  /// source was added.
  bool opt_in = false;
};

struct MeshEntry {
  std::string id, source, file, object_class, split;
  /// The vehicle's length in metres; when > 0 the mesh is scaled to it (uniformly) instead of
  /// by the source's `scale`, for sources whose files come in mixed units.
  double length_m = 0.0;
  /// Overrides the source's front: 0 inherit, +1 front at +length, -1 front at -length.
  int front = 0;
  /// Further files of the same vehicle in the same file frame, appended to `file`'s mesh
  /// (UFO:AI keeps a car's wheels in a second file).
  std::vector<std::string> parts;
};

/// One mesh ready for simulation: metres, object frame (x along the length, z up, origin at the
/// centre of its bounding box), with its box (centre 0, yaw 0).
struct LibraryMesh {
  MeshEntry entry;
  MeshSource source;
  std::string path;  ///< the file it was loaded from
  TriangleMesh mesh;
  OrientedBox box;
  std::uint64_t geometry_hash = 0;
  /// A spliced variant's other mesh (sim/augmentation.h); empty for every other mesh.
  std::string splice_partner;
};

struct MeshLibraryConfig {
  /// The catalogue (config/meshes.yaml of the package).
  std::string catalogue;
  /// Where packages are downloaded and extracted; default $LIDAR_COMPLETION_CACHE or
  /// ~/.cache/lidar_completion.
  std::string cache_dir;
  /// Only these sources (empty: every source not marked opt_in; "all": every source).
  std::vector<std::string> sources;
  /// Only these splits (empty: all).
  std::vector<std::string> splits;
  /// Fetch missing packages with `apt-get download`; when false a missing source is an error.
  bool allow_download = true;

  static std::string defaultCacheDir();
};

/// The valid split and class names.
const std::vector<std::string>& splitNames();
const std::vector<std::string>& objectClassNames();

class MeshLibrary {
 public:
  /// Reads the catalogue, fetches what is missing (progress on `log` when given), loads every
  /// mesh. Throws std::runtime_error with the reason (bad catalogue line, failed download,
  /// unreadable mesh).
  static MeshLibrary load(const MeshLibraryConfig& config, std::ostream* log = nullptr);
  /// The catalogue alone (no download): sources and entries, validated.
  static void readCatalogue(const std::string& path, std::vector<MeshSource>& sources,
                            std::vector<MeshEntry>& entries);

  const std::vector<LibraryMesh>& meshes() const { return meshes_; }
  std::vector<const LibraryMesh*> split(const std::string& name) const;
  /// Every mesh, by pointer (what DriveSimulator and the data sets take).
  std::vector<const LibraryMesh*> all() const;
  /// Entries dropped as exact geometry duplicates: "id (duplicate of other_id)".
  const std::vector<std::string>& duplicates() const { return duplicates_; }
  /// JSON array: per mesh id, class, split, package, licence, file, length/width/height, hash.
  std::string manifestJson() const;

 private:
  std::vector<LibraryMesh> meshes_;
  std::vector<std::string> duplicates_;
};

/// Maps a mesh from its file axes (given `up`) and units into the object frame (see LibraryMesh):
/// up to +z, the longer horizontal extent to x with the front at +x (PCN's canonical cars face +x),
/// centred on its bounding box, in metres.
TriangleMesh toObjectFrame(const TriangleMesh& mesh, const std::string& up, double scale,
                           bool front_negative = false);

}  // namespace lidar_completion
