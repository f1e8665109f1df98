#pragma once
/// Data-parallel training across processes and machines on libtorch's c10d engine (TCPStore
/// rendezvous, ProcessGroupGloo over TCP), as torchrun sets it up: every rank holds the whole
/// network, trains on its shard of each global batch, and all-reduces (averages) the gradients
/// after every backward, so every rank's optimiser takes the same step. No torch header here.
#include <string>

namespace lidar_completion {

struct DistributedConfig {
  int world_size = 1;  ///< number of ranks (processes); 1 = single-process training
  int rank = 0;        ///< this process, in [0, world_size)
  std::string master_addr = "127.0.0.1";  ///< host of rank 0 (the rendezvous store)
  int master_port = 29500;                ///< TCP port of the store on rank 0
  /// Seconds to wait for the other ranks: at rendezvous and in every all-reduce. A rank that dies
  /// or never joins makes the others fail within it, naming the rank.
  double timeout_s = 120;
  /// All ranks must train with the same configuration: a digest of it (the CLI: SHA-256 of the
  /// config file and the command-line overrides), compared through the store at start.
  std::string config_digest;
  /// Gradients all-reduced as one flattened bucket (true) or one tensor per parameter (false,
  /// kept for the benchmark that compares them).
  bool flat_bucket = true;

  bool enabled() const { return world_size > 1; }
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  /// torchrun's variables WORLD_SIZE, RANK, MASTER_ADDR and MASTER_PORT where they are set (a
  /// malformed value throws std::invalid_argument naming it), the defaults otherwise.
  static DistributedConfig fromEnvironment();
};

}  // namespace lidar_completion
