#pragma once
/// gnuplot, the one plotting tool of the package's curves and pictures (an optional Debian
/// package, gnuplot-nox): the trainer's curves, the evaluator's grids, the distillation plot.

#include <string>

namespace lidar_completion {

/// True when `gnuplot` is on PATH.
bool gnuplotAvailable();

/// Writes `script` to `script_path` and runs gnuplot on it (its messages dropped when `quiet`).
/// Returns false, with the reason in `error` if given, when the script cannot be written or
/// gnuplot is missing or fails.
bool runGnuplot(const std::string& script_path, const std::string& script, bool quiet,
                std::string* error = nullptr);

}  // namespace lidar_completion
