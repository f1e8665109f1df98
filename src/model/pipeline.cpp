#include "lidar_completion/model/pipeline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lidar_completion {

void PipelineConfig::validate() const {
  if (min_points < 1)
    throw std::invalid_argument("min_points must be >= 1");
  if (max_points < min_points)
    throw std::invalid_argument("max_points must be >= min_points");
  if (!(max_fidelity > 0) || !(max_mmd > 0))
    throw std::invalid_argument("max_fidelity and max_mmd must be > 0");
  if (track_memory < 1)
    throw std::invalid_argument("track_memory must be >= 1");
}

const char* statusName(ObjectStatus status) {
  switch (status) {
    case ObjectStatus::ok:
      return "ok";
    case ObjectStatus::low_quality:
      return "low_quality";
    case ObjectStatus::too_few_points:
      return "too_few_points";
    case ObjectStatus::too_many_points:
      return "too_many_points";
    case ObjectStatus::non_finite:
      return "non_finite";
    case ObjectStatus::bad_box:
      return "bad_box";
    case ObjectStatus::inference_error:
      return "inference_error";
  }
  return "unknown";
}

CompletionPipeline::CompletionPipeline(std::unique_ptr<Completer> completer,
                                       std::shared_ptr<const ReferenceBank> bank,
                                       PipelineConfig config)
    : completer_(std::move(completer)), bank_(std::move(bank)), config_(config) {
  if (!completer_)
    throw std::invalid_argument("CompletionPipeline: no completer");
  config_.validate();
}

void CompletionPipeline::setQualityGate(double max_fidelity, double max_mmd, bool compute_mmd) {
  PipelineConfig next = config_;
  next.max_fidelity = max_fidelity;
  next.max_mmd = max_mmd;
  next.compute_mmd = compute_mmd;
  next.validate();
  config_ = next;
}

void CompletionPipeline::setKeepMeasuredPoints(bool keep) {
  config_.keep_measured_points = keep;
}

std::vector<float> ObjectResult::measuredMask() const {
  std::vector<float> mask(completed.size(), 0.0f);
  std::fill(mask.end() - static_cast<std::ptrdiff_t>(points_measured), mask.end(), 1.0f);
  return mask;
}

ObjectResult CompletionPipeline::process(const PointCloud& points,
                                         const std::optional<OrientedBox>& given_box,
                                         std::int64_t track_id) {
  const auto start = std::chrono::steady_clock::now();
  ObjectResult r;
  r.points_in = points.size();
  auto fail = [&](ObjectStatus s, const std::string& m) {
    r.status = s;
    r.message = m;
    r.latency_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  if (points.size() < config_.min_points) {
    return fail(ObjectStatus::too_few_points, std::to_string(points.size()) + " points, need " +
                                                  std::to_string(config_.min_points));
  }
  if (points.size() > config_.max_points) {
    return fail(ObjectStatus::too_many_points, std::to_string(points.size()) +
                                                   " points, the limit is " +
                                                   std::to_string(config_.max_points));
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      return fail(ObjectStatus::non_finite, "point " + std::to_string(i) + " is not finite");
  }
  try {
    r.box = given_box ? *given_box : fitOrientedBox(points);
    if (!(r.box.length > 0 && r.box.width > 0 && r.box.height > 0) || !r.box.center.allFinite() ||
        !std::isfinite(r.box.yaw)) {
      return fail(ObjectStatus::bad_box, "the box has a zero or non-finite size or pose");
    }
  } catch (const std::exception& e) {
    return fail(ObjectStatus::bad_box, e.what());
  }
  CanonicalFrame frame;
  PointCloud canonical, completion;
  try {
    frame = CanonicalFrame::fromBox(r.box);
    canonical = frame.toCanonical(points);
    const auto inference_start = std::chrono::steady_clock::now();
    completion = completer_->complete(canonical);
    r.inference_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                               inference_start)
                         .count();
  } catch (const std::exception& e) {
    return fail(ObjectStatus::inference_error, e.what());
  }
  // A non-finite completion (an absurd box scale, say) is never published as ok.
  for (const auto& p : completion) {
    if (!p.allFinite())
      return fail(ObjectStatus::inference_error,
                  "the network output is not finite (check the box)");
  }
  const auto metrics_start = std::chrono::steady_clock::now();
  r.fidelity = fidelity(canonical, completion);
  if (config_.compute_mmd && bank_)
    r.mmd = bank_->closest(completion).cd_l2;
  if (track_id >= 0) {
    std::shared_ptr<const PointCloud> previous;
    {
      std::lock_guard<std::mutex> lock(previous_mutex_);
      const auto it = previous_.find(track_id);
      if (it != previous_.end())
        previous = it->second.second;
    }
    if (previous)
      r.consistency = chamferMetrics(*previous, completion).cd_l1;
    std::lock_guard<std::mutex> lock(previous_mutex_);
    previous_[track_id] = {++counter_, std::make_shared<const PointCloud>(completion)};
    if (previous_.size() > config_.track_memory) {
      auto oldest = previous_.begin();
      for (auto p = previous_.begin(); p != previous_.end(); ++p) {
        if (p->second.first < oldest->second.first)
          oldest = p;
      }
      previous_.erase(oldest);
    }
  }
  r.metrics_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - metrics_start)
          .count();
  r.completed = frame.fromCanonical(completion);
  for (const auto& p : r.completed) {
    if (!p.allFinite()) {
      r.completed.clear();
      return fail(ObjectStatus::inference_error,
                  "the completion overflows in the sensor frame (check the box and points)");
    }
  }
  r.points_out = r.completed.size();
  if (config_.keep_measured_points) {
    r.completed.insert(r.completed.end(), points.begin(), points.end());
    r.points_measured = points.size();
  }
  const bool low = r.fidelity > config_.max_fidelity || (r.mmd >= 0 && r.mmd > config_.max_mmd);
  r.status = low ? ObjectStatus::low_quality : ObjectStatus::ok;
  r.message = low ? "quality gate: fidelity " + std::to_string(r.fidelity) + ", mmd " +
                        std::to_string(r.mmd)
                  : "ok";
  r.latency_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace lidar_completion
