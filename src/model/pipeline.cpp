#include "lidar_completion/model/pipeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "lidar_completion/core/point_support.h"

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
  track_accumulation.validate();
  vehicle_box.validate();
  parked_box_refit.validate();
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

const char* mmdRefreshName(MmdRefresh refresh) {
  switch (refresh) {
    case MmdRefresh::every:
      return "every";
    case MmdRefresh::budget:
      return "budget";
    case MmdRefresh::off:
      return "off";
  }
  return "unknown";
}

MmdRefresh parseMmdRefresh(const std::string& name) {
  for (MmdRefresh r : {MmdRefresh::every, MmdRefresh::budget, MmdRefresh::off}) {
    if (name == mmdRefreshName(r))
      return r;
  }
  throw std::invalid_argument("mmd_refresh must be every, budget or off, got '" + name + "'");
}

const char* mmdGateName(MmdGate gate) {
  switch (gate) {
    case MmdGate::not_checked:
      return "not_checked";
    case MmdGate::within:
      return "within";
    case MmdGate::exceeded:
      return "exceeded";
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
  setTrackAccumulation(config_.track_accumulation);
}

void CompletionPipeline::setQualityGate(double max_fidelity, double max_mmd, bool compute_mmd) {
  PipelineConfig next = config_;
  next.max_fidelity = max_fidelity;
  next.max_mmd = max_mmd;
  next.compute_mmd = compute_mmd;
  next.validate();
  config_ = next;
}

void CompletionPipeline::setMmdRefresh(MmdRefresh refresh) {
  config_.mmd_refresh = refresh;
}

void CompletionPipeline::setKeepMeasuredPoints(bool keep) {
  config_.keep_measured_points = keep;
}

void CompletionPipeline::setPointSupport(bool on) {
  config_.point_support = on;
}

void CompletionPipeline::setTrackAccumulation(const TrackAccumulationConfig& config) {
  config.validate();
  if (config == config_.track_accumulation && (accumulator_ != nullptr) == config.enabled)
    return;
  config_.track_accumulation = config;
  accumulator_ = config.enabled ? std::make_unique<TrackAccumulator>(config) : nullptr;
}

std::vector<float> ObjectResult::measuredMask() const {
  std::vector<float> mask(completed.size(), 0.0f);
  std::fill(mask.end() - static_cast<std::ptrdiff_t>(points_measured), mask.end(), 1.0f);
  return mask;
}

std::optional<std::pair<ObjectStatus, std::string>> CompletionPipeline::inputProblem(
    const PointCloud& points) const {
  if (points.size() < config_.min_points) {
    return std::make_pair(
        ObjectStatus::too_few_points,
        std::to_string(points.size()) + " points, need " + std::to_string(config_.min_points));
  }
  if (points.size() > config_.max_points) {
    return std::make_pair(ObjectStatus::too_many_points, std::to_string(points.size()) +
                                                             " points, the limit is " +
                                                             std::to_string(config_.max_points));
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      return std::make_pair(ObjectStatus::non_finite,
                            "point " + std::to_string(i) + " is not finite");
  }
  return std::nullopt;
}

void CompletionPipeline::measureQuality(const PointCloud& canonical, const PointCloud& completion,
                                        std::int64_t track_id, double stamp_s, ObjectResult* r) {
  const auto start = std::chrono::steady_clock::now();
  // One tree over the completion for Fidelity, the gate and Consistency (and the track's next
  // Consistency): three builds fewer per object than each metric building its own.
  const auto indexed = std::make_shared<const IndexedCloud>(completion);
  r->fidelity = fidelity(canonical, *indexed);
  double exact_mmd = -1;
  std::tie(r->mmd_gate, exact_mmd) = gateMmd(*indexed);
  r->mmd = exact_mmd;
  r->mmd_age_s = exact_mmd >= 0 ? 0.0 : -1.0;
  if (track_id >= 0) {
    const auto [track_mmd, track_mmd_stamp] =
        rememberTrack(track_id, indexed, stamp_s, exact_mmd, &r->consistency);
    if (exact_mmd < 0 && track_mmd >= 0) {  // the track's latest exact value (budget refresh)
      r->mmd = track_mmd;
      r->mmd_age_s = std::max(0.0, stamp_s - track_mmd_stamp);
    }
  }
  r->metrics_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

namespace {

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

CompletionPipeline::Prepared CompletionPipeline::prepare(
    const PointCloud& points, const std::optional<OrientedBox>& box,
    const std::optional<Eigen::Isometry3d>& to_fixed, std::int64_t track_id, double stamp_s) {
  Prepared p;
  p.start = std::chrono::steady_clock::now();
  p.r.points_in = points.size();
  if (const auto problem = inputProblem(points)) {
    fail(&p, problem->first, problem->second);
    return p;
  }
  try {
    p.r.box = box ? *box
              : config_.fit_vehicle_boxes
                  ? fitVehicleBox(points, Eigen::Vector2d::Zero(), config_.vehicle_box)
                  : fitOrientedBox(points);
    if (!p.r.box.usable()) {
      fail(&p, ObjectStatus::bad_box, "the box has a zero or non-finite size or pose");
      return p;
    }
  } catch (const std::exception& e) {
    fail(&p, ObjectStatus::bad_box, e.what());
    return p;
  }
  // Only a given box: a fitted one's heading is ambiguous by 180 degrees from sweep to sweep.
  if (accumulator_ && box && track_id >= 0) {
    TrackAccumulator::Result seen = accumulator_->accumulate(track_id, points, p.r.box, stamp_s,
                                                             to_fixed ? &*to_fixed : nullptr);
    p.accumulated = std::move(seen.points);
    p.use_accumulated = true;
    p.r.points_accumulated = p.accumulated.size() - points.size();
    p.r.sweeps_accumulated = seen.sweeps;
    p.r.track_restarted = seen.restarted;
    p.r.track_jitter_gated = seen.jitter_gated;
    p.r.track_parked = seen.parked;
    if (seen.parked && config_.parked_box_refit.enabled)
      refitParkedBox(&p);
  }
  try {
    p.frame = CanonicalFrame::fromBox(p.r.box);
    p.canonical = p.frame.toCanonical(p.input(points));
  } catch (const std::exception& e) {
    fail(&p, ObjectStatus::inference_error, e.what());
  }
  return p;
}

void CompletionPipeline::refitParkedBox(Prepared* p) const {
  try {
    const std::optional<OrientedBox> refit =
        refitVehicleBox(p->accumulated, p->r.box, config_.parked_box_refit, config_.vehicle_box);
    if (refit && refit->usable()) {
      p->r.box = *refit;
      p->r.box_refitted = true;
    }
  } catch (const std::exception&) {
    // The given box stands: the accumulated points are the checked input and its memory.
  }
}

void CompletionPipeline::fail(Prepared* p, ObjectStatus status, const std::string& message) {
  p->failed = true;
  p->r.status = status;
  p->r.message = message;
  p->r.completed.clear();
  p->r.seen_distance.clear();
  p->r.mirror_distance.clear();
  p->r.latency_ms = millisecondsSince(p->start);
}

void CompletionPipeline::finish(Prepared* p, const PointCloud& object_points,
                                const PointCloud& completion, std::int64_t track_id,
                                double stamp_s) {
  ObjectResult& r = p->r;
  const PointCloud& points = p->input(object_points);
  // A non-finite completion (an absurd box scale, say) is never published as ok.
  for (const auto& q : completion) {
    if (!q.allFinite())
      return fail(p, ObjectStatus::inference_error,
                  "the network output is not finite (check the box)");
  }
  measureQuality(p->canonical, completion, track_id, stamp_s, &r);
  r.completed = p->frame.fromCanonical(completion);
  for (const auto& q : r.completed) {
    if (!q.allFinite())
      return fail(p, ObjectStatus::inference_error,
                  "the completion overflows in the sensor frame (check the box and points)");
  }
  r.points_out = r.completed.size();
  if (config_.keep_measured_points) {
    r.completed.insert(r.completed.end(), points.begin(), points.end());
    r.points_measured = points.size();
  }
  if (config_.point_support) {
    PointSupport support = pointSupport(r.completed, points, r.box);
    r.seen_distance = std::move(support.seen_m);
    r.mirror_distance = std::move(support.mirror_m);
  }
  const bool low = r.fidelity > config_.max_fidelity || r.mmd_gate == MmdGate::exceeded;
  r.status = low ? ObjectStatus::low_quality : ObjectStatus::ok;
  r.message = low ? "quality gate: fidelity " + std::to_string(r.fidelity) + ", mmd " +
                        mmdGateName(r.mmd_gate) + " " + std::to_string(config_.max_mmd)
                  : "ok";
  r.latency_ms = millisecondsSince(p->start);
}

ObjectResult CompletionPipeline::process(const PointCloud& points,
                                         const std::optional<OrientedBox>& box,
                                         std::int64_t track_id, double stamp_s,
                                         const std::optional<Eigen::Isometry3d>& to_fixed) {
  Prepared p = prepare(points, box, to_fixed, track_id, stamp_s);
  if (p.failed)
    return p.r;
  PointCloud completion;
  try {
    const auto inference_start = std::chrono::steady_clock::now();
    completion = completer_->complete(p.canonical, BoxProportions::of(p.r.box));
    p.r.inference_ms = millisecondsSince(inference_start);
  } catch (const std::exception& e) {
    fail(&p, ObjectStatus::inference_error, e.what());
    return p.r;
  }
  finish(&p, points, completion, track_id, stamp_s);
  return p.r;
}

std::pair<MmdGate, double> CompletionPipeline::gateMmd(const IndexedCloud& completion) const {
  if (!config_.compute_mmd || !bank_)
    return {MmdGate::not_checked, -1.0};
  if (config_.mmd_refresh == MmdRefresh::every) {
    const double exact = bank_->closest(completion.points).cd_l2;
    return {exact <= config_.max_mmd ? MmdGate::within : MmdGate::exceeded, exact};
  }
  return {bank_->within(completion, config_.max_mmd) ? MmdGate::within : MmdGate::exceeded, -1.0};
}

std::pair<double, double> CompletionPipeline::rememberTrack(
    std::int64_t track_id, std::shared_ptr<const IndexedCloud> completion, double stamp_s,
    double exact_mmd, double* consistency) {
  std::shared_ptr<const IndexedCloud> previous;
  {
    std::lock_guard<std::mutex> lock(tracks_mutex_);
    const auto it = tracks_.find(track_id);
    if (it != tracks_.end())
      previous = it->second.completion;
  }
  if (previous)  // outside the lock: other tracks go on meanwhile
    *consistency = chamferL1(*previous, *completion);
  std::lock_guard<std::mutex> lock(tracks_mutex_);
  const bool known = tracks_.count(track_id) > 0;
  Track& track = tracks_[track_id];
  if (!known)
    track.first_stamp_s = stamp_s;
  track.last_use = ++counter_;
  track.completion = std::move(completion);
  track.stamp_s = stamp_s;
  track.measured = exact_mmd >= 0;
  if (exact_mmd >= 0) {
    track.mmd = exact_mmd;
    track.mmd_stamp_s = stamp_s;
  }
  const std::pair<double, double> latest{track.mmd, track.mmd_stamp_s};
  if (tracks_.size() > config_.track_memory) {
    auto oldest = tracks_.begin();
    for (auto t = tracks_.begin(); t != tracks_.end(); ++t) {
      if (t->second.last_use < oldest->second.last_use)
        oldest = t;
    }
    tracks_.erase(oldest);
  }
  return latest;
}

const CompletionPipeline::Track* CompletionPipeline::nextToRefresh(double due_age_s,
                                                                   std::int64_t* id,
                                                                   bool* due) const {
  // A track's value (or, without one, its first completion) against its latest completion:
  // the age its next object would publish. Due tracks first, the most overdue first; then the
  // oldest. A track that is no longer seen has a small age and never blocks a due one.
  // Rank (lower first): due before not due; among due the largest age, among the rest the
  // oldest stamp the value (or first completion) refers to.
  const Track* pick = nullptr;
  std::pair<int, double> pick_rank;
  for (const auto& [track_id, track] : tracks_) {
    if (track.measured)
      continue;
    const double since = track.mmd < 0 ? track.first_stamp_s : track.mmd_stamp_s;
    const double age = track.stamp_s - since;
    const bool track_due = age >= due_age_s;
    const std::pair<int, double> rank{track_due ? 0 : 1, track_due ? -age : since};
    if (!pick || rank < pick_rank) {
      pick = &track;
      pick_rank = rank;
      *id = track_id;
    }
  }
  *due = pick && pick_rank.first == 0;
  return pick;
}

CompletionPipeline::MmdRefreshReport CompletionPipeline::refreshMmd(
    double budget_ms, const std::function<bool()>& interrupt, double due_age_s) {
  MmdRefreshReport report;
  const auto start = std::chrono::steady_clock::now();
  auto elapsedMs = [&] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  };
  const bool active = bank_ && config_.compute_mmd && config_.mmd_refresh == MmdRefresh::budget;
  while (active) {
    std::int64_t id = 0;
    std::shared_ptr<const IndexedCloud> completion;
    double stamp = 0;
    bool due = false;
    {
      std::lock_guard<std::mutex> lock(tracks_mutex_);
      const Track* pick = nextToRefresh(due_age_s, &id, &due);
      if (!pick)
        break;
      completion = pick->completion;
      stamp = pick->stamp_s;
    }
    // Due tracks come first, so once the pick is not due, no other is.
    if (!due && (elapsedMs() >= budget_ms || (interrupt && interrupt())))
      break;
    const double exact = bank_->closest(completion->points).cd_l2;
    ++report.refreshed;
    report.due += due ? 1 : 0;
    std::lock_guard<std::mutex> lock(tracks_mutex_);
    const auto it = tracks_.find(id);
    if (it == tracks_.end())
      continue;  // forgotten meanwhile
    it->second.mmd = exact;
    it->second.mmd_stamp_s = stamp;
    it->second.measured = it->second.completion == completion;
  }
  {
    std::lock_guard<std::mutex> lock(tracks_mutex_);
    for (const auto& [track_id, track] : tracks_)
      report.pending += track.measured ? 0 : 1;
  }
  report.ms = elapsedMs();
  return report;
}

}  // namespace lidar_completion
