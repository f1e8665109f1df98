#pragma once
/// What a model file is: the manifest beside every weights file (models/NAME.pt + NAME.yaml).
/// Loading checks it: a wrong architecture, an unreadable format version or a checksum mismatch
/// is a ModelError with the reason, never a crash.

#include <map>
#include <stdexcept>
#include <string>

namespace YAML {
class Node;
class Emitter;
}  // namespace YAML

namespace lidar_completion {

class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Network shape. Tensor shapes: input [B, N, 3] (canonical frame), coarse [B, coarse_points, 3],
/// fine [B, output_points, 3].
struct NetworkConfig {
  /// online | seeded | pcn | foldingnet | torchscript
  std::string architecture = "online";
  // Encoder (PointNet, two stages as in PCN): stage 1 widths, stage 2 widths; the last width of
  // stage 2 is the global feature size.
  int encoder1_hidden = 32, encoder1_out = 64;
  int encoder2_hidden = 128, global_features = 256;
  // Decoder.
  int coarse_points = 128;   ///< predicted points of the coarse stage (online, seeded, pcn)
  int coarse_hidden = 512;   ///< width of the coarse MLP
  int grid_size = 4;         ///< folding grid side: each coarse point becomes grid_size^2 points
  double grid_scale = 0.05;  ///< half extent of the folding grid (canonical units)
  int fold_hidden = 128;     ///< width of the folding MLP
  /// Points in; larger inputs are subsampled (uniform without replacement, fixed seed) to this.
  int max_input_points = 2048;
  /// seeded only: input points (farthest-point sampled) that join the predicted coarse points as
  /// seeds of the folding, each with its encoder feature; fewer real points are repeated.
  int input_seeds = 0;
  /// seeded only: the input seeds mirrored across the car's length-up plane (canonical z -> -z)
  /// are seeds too: cars are left-right symmetric in their box frame.
  bool mirror_seeds = true;
  /// seeded only: a local refinement after the folding when > 0: each output point moves by an
  /// offset computed from the positions of its refine_neighbors nearest input points relative
  /// to it (max-pooled), with the global feature. 0 = off.
  int refine_neighbors = 0;
  int refine_hidden = 64;  ///< width of the refinement MLPs
  /// The box's proportions (core/canonical_frame.h BoxProportions: width and height over length)
  /// as a second input, added to the global feature through a small MLP: the box tells the car's
  /// width and height, which a sparse scan does not show. Not for torchscript. Off by default
  /// (and in every manifest written before it existed). On the simulated cars it made unseen
  /// cars worse: the proportions name the training car (docs/RESULTS.md, session 23).
  bool box_input = false;
  /// The encoder reads the input and its mirror image (canonical z -> -z) as one cloud, so the
  /// global feature does not depend on which side of the car was seen; the per-point features
  /// stay those of the input's own points. Not for torchscript. Off by default (and in every
  /// manifest written before it existed).
  bool mirror_encoder = false;
  /// Each input is mirrored (canonical z -> -z) when its points lie mostly at z > 0 (the sum of
  /// their z is positive), and its completion is mirrored back: the network only ever sees a car
  /// from its z < 0 side, at no cost, so a car seen from its left and from its right is
  /// completed as mirror images of each other. Not for torchscript. Off by default (and in
  /// every manifest written before it existed).
  bool canonical_side = false;

  /// Seeds of the folding: coarse_points (+ input_seeds, x2 with mirror_seeds, for seeded).
  int seedCount() const;
  /// Points the network outputs: seedCount() * grid_size^2 (online, seeded, pcn) or grid_size^2
  /// (foldingnet).
  int outputPoints() const;
  /// Throws std::invalid_argument naming the bad field (a bad configuration, as every config
  /// struct; ModelManifest::load turns it into a ModelError naming the file).
  void validate() const;

  /// The paper's PCN: 2,048 inputs, 1,024 coarse, 16,384 fine by 4x4 folding (6.86 M parameters).
  static NetworkConfig pcn();
  /// FoldingNet as a completion backbone: 128 x 128 grid = 16,384 points, two foldings.
  static NetworkConfig foldingnet();
  /// The online CPU model: real points in, 2,048 out (128 coarse x 4 x 4).
  static NetworkConfig online();
  /// The online model with input seeds: 64 predicted + 32 input + 32 mirrored seeds, x 4 x 4 =
  /// 2,048 out.
  static NetworkConfig seeded();
  /// The defaults of an architecture name (online for torchscript); std::invalid_argument when
  /// unknown.
  static NetworkConfig forArchitecture(const std::string& architecture);

  /// Reads the keys of a `network:` YAML map over the defaults of its architecture. An unknown
  /// key or a value of the wrong type is a std::invalid_argument naming it. The one list of
  /// network keys.
  static NetworkConfig fromYaml(const YAML::Node& node);
  /// Writes every key (and output_points) into an open YAML map.
  void toYaml(YAML::Emitter& out) const;
};

struct ModelManifest {
  int format_version = 1;
  NetworkConfig network;
  std::string weights_file;  ///< relative to the manifest
  std::string weights_sha256;
  std::string frame =
      "pcn_canonical";  ///< what the network expects: box centre 0, length 1 along +x, up +y
  std::string libtorch_version;
  // How it was trained.
  std::string loss_name;
  std::map<std::string, std::string> loss_params;
  /// Terms added to the loss in training (TrainConfig's repulsion, aux and low-band terms), by
  /// name, each with its settings as text (e.g. low_band: "weight 0.5, band 0.1, two-sided");
  /// empty: none (every model before session 36, and any trained without them).
  std::map<std::string, std::string> loss_terms;
  std::string dataset, split = "train";
  long long steps = 0;  ///< this run's steps (a fine-tune's: past its init_model)
  long long seed = 0;
  /// The model it was fine-tuned from (TrainConfig::init_model); empty: random initial weights.
  std::string init_model;
  /// The steps of init_model's whole lineage (its steps and its own init_steps), so that a
  /// fine-tune's manifest still says how long its weights trained; 0 without init_model.
  long long init_steps = 0;
  long long lineageSteps() const { return steps + init_steps; }
  long long batch_size = 0;  ///< the global batch (all ranks together); 0 = not recorded
  int world_size = 1;        ///< ranks that trained it (data parallel)
  /// The products' type in training (float32 or bfloat16; the weights are float32 either way);
  /// empty: not recorded (manifests before session 18).
  std::string training_matmul_dtype;
  std::map<std::string, double> metrics;  ///< e.g. val_cd_l1_x1e3

  /// The newest format this build reads.
  static constexpr int kFormatVersion = 1;
  /// Reads NAME.yaml; throws ModelError on a missing file, bad YAML, unknown architecture or
  /// a newer format version.
  static ModelManifest load(const std::string& path);
  void save(const std::string& path) const;
};

/// Whether `name` is a type training's products may use: float32 or bfloat16
/// (TrainConfig::training_matmul_dtype and the manifest's record of it).
bool isTrainingMatmulDtype(const std::string& name);

/// The manifest path beside a model file (models/x.pt -> models/x.yaml) and back.
std::string manifestPathFor(const std::string& model_path);

}  // namespace lidar_completion
