// Association, ATE and RPE of two TUM trajectories, with evo's definitions (evo 1.38.1:
// core/sync.py, core/metrics.py, core/filters.py).
#include "signature_slam/eval/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "signature_slam/common/config.hpp"

namespace signature_slam {
namespace {

// The stamp as the double that parsing its decimal text gives (what evo compares).
double stamp_seconds(StampNs ns) {
  return std::strtod(format_stamp(ns).c_str(), nullptr);
}

std::string format(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::vector<double> sorted_seconds(const Trajectory& trajectory, const char* name) {
  std::vector<double> out;
  out.reserve(trajectory.size());
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (i > 0 && trajectory[i].stamp_ns < trajectory[i - 1].stamp_ns)
      throw TrajectoryEvaluationError(std::string(name) + " stamps are not in order (pose " +
                                      std::to_string(i) + " is before pose " +
                                      std::to_string(i - 1) + ")");
    out.push_back(stamp_seconds(trajectory[i].stamp_ns));
  }
  return out;
}

// evo's matching_time_indices on sorted stamps: for each stamp of `a`, the index into `b` of
// the nearest stamp within max_diff, or -1.
std::vector<long> nearest_indices(const std::vector<double>& a, const std::vector<double>& b,
                                  double max_diff) {
  std::vector<long> out(a.size(), -1);
  if (b.empty()) return out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double t = a[i];
    if (t < b.front() - max_diff || t > b.back() + max_diff) continue;
    std::size_t upper =
        static_cast<std::size_t>(std::upper_bound(b.begin(), b.end(), t) - b.begin());
    if (upper >= b.size()) upper = b.size() - 1;
    const double diff_ub = b[upper] - t;
    const double diff_lb = upper > 0 ? t - b[upper - 1] : INFINITY;
    if (diff_ub <= max_diff && diff_ub < diff_lb) {
      out[i] = static_cast<long>(upper);
    } else if (diff_lb <= max_diff && diff_lb <= diff_ub) {
      out[i] = static_cast<long>(upper) - 1;
    }
  }
  return out;
}

}  // namespace

const char* alignment_name(Alignment alignment) {
  switch (alignment) {
    case Alignment::kNone:
      return "none";
    case Alignment::kSe3:
      return "se3";
    case Alignment::kSim3:
      return "sim3";
  }
  return "?";
}

Alignment parse_alignment(const std::string& name) {
  for (const Alignment a : {Alignment::kNone, Alignment::kSe3, Alignment::kSim3})
    if (name == alignment_name(a)) return a;
  throw std::invalid_argument("alignment '" + name + "' is not one of none, se3, sim3");
}

const char* delta_unit_name(DeltaUnit unit) {
  switch (unit) {
    case DeltaUnit::kFrames:
      return "frames";
    case DeltaUnit::kMetres:
      return "m";
    case DeltaUnit::kSeconds:
      return "s";
  }
  return "?";
}

DeltaUnit parse_delta_unit(const std::string& name) {
  for (const DeltaUnit u : {DeltaUnit::kFrames, DeltaUnit::kMetres, DeltaUnit::kSeconds})
    if (name == delta_unit_name(u)) return u;
  throw std::invalid_argument("delta unit '" + name + "' is not one of frames, m, s");
}

PosePairs associate(const Trajectory& reference, const Trajectory& estimate, double max_diff_s) {
  if (!(std::isfinite(max_diff_s) && max_diff_s >= 0.0))
    throw std::invalid_argument("associate: max_diff_s must be >= 0 s");
  if (reference.empty() || estimate.empty())
    throw TrajectoryEvaluationError(std::string("the ") +
                                    (reference.empty() ? "reference" : "estimate") +
                                    " trajectory has no poses");
  const bool reference_shorter = reference.size() < estimate.size();
  const Trajectory& shorter = reference_shorter ? reference : estimate;
  const Trajectory& longer = reference_shorter ? estimate : reference;
  const std::vector<long> match = nearest_indices(
      sorted_seconds(shorter, reference_shorter ? "reference" : "estimate"),
      sorted_seconds(longer, reference_shorter ? "estimate" : "reference"), max_diff_s);
  PosePairs out;
  for (std::size_t i = 0; i < match.size(); ++i) {
    if (match[i] < 0) continue;
    const StampedPose& other = longer[static_cast<std::size_t>(match[i])];
    out.reference.push_back(reference_shorter ? shorter[i] : other);
    out.estimate.push_back(reference_shorter ? other : shorter[i]);
  }
  if (out.reference.empty())
    throw TrajectoryEvaluationError("no estimate stamp (of " + std::to_string(estimate.size()) +
                                    ") is within " + format(max_diff_s) +
                                    " s of a reference stamp (of " +
                                    std::to_string(reference.size()) + ")");
  return out;
}

ErrorStats error_stats(std::vector<double> errors) {
  if (errors.empty()) throw std::invalid_argument("error_stats: no errors");
  ErrorStats s;
  s.count = errors.size();
  const double n = static_cast<double>(errors.size());
  double sum = 0.0, squares = 0.0;
  for (const double e : errors) {
    sum += e;
    squares += e * e;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(squares / n);
  double deviations = 0.0;
  for (const double e : errors) deviations += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(deviations / n);
  std::sort(errors.begin(), errors.end());
  const std::size_t mid = errors.size() / 2;
  s.median = errors.size() % 2 == 1 ? errors[mid] : 0.5 * (errors[mid - 1] + errors[mid]);
  s.min = errors.front();
  s.max = errors.back();
  return s;
}

std::vector<double> ate_errors(const PosePairs& pairs) {
  std::vector<double> out;
  out.reserve(pairs.estimate.size());
  for (std::size_t k = 0; k < pairs.estimate.size(); ++k)
    out.push_back(
        (pairs.estimate[k].pose.translation() - pairs.reference[k].pose.translation()).norm());
  return out;
}

namespace {

// rpe_index_pairs for a delta already checked.
std::vector<std::pair<std::size_t, std::size_t>> rpe_steps(const Trajectory& estimate, double delta,
                                                           DeltaUnit unit) {
  std::vector<std::size_t> ids;
  if (!estimate.empty()) ids.push_back(0);
  double travelled = 0.0;  // m, path since the last id (evo's filter_pairs_by_path)
  for (std::size_t i = 1; i < estimate.size(); ++i) {
    travelled += (estimate[i].pose.translation() - estimate[i - 1].pose.translation()).norm();
    const double elapsed =
        static_cast<double>(estimate[i].stamp_ns - estimate[ids.back()].stamp_ns) * 1e-9;
    const bool step = unit == DeltaUnit::kFrames   ? i % static_cast<std::size_t>(delta) == 0
                      : unit == DeltaUnit::kMetres ? travelled >= delta
                                                   : elapsed >= delta;
    if (!step) continue;
    ids.push_back(i);
    travelled = 0.0;
  }
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t k = 1; k < ids.size(); ++k) out.emplace_back(ids[k - 1], ids[k]);
  if (out.empty())
    throw TrajectoryEvaluationError("RPE: a step of " + format(delta) + " " +
                                    delta_unit_name(unit) + " gives no pose pair among " +
                                    std::to_string(estimate.size()) + " poses");
  return out;
}

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> rpe_index_pairs(const Trajectory& estimate,
                                                                 double delta, DeltaUnit unit) {
  EvaluationOptions step;
  step.delta = delta;
  step.delta_unit = unit;
  check_config(step);
  return rpe_steps(estimate, delta, unit);
}

std::vector<double> rpe_errors(const PosePairs& pairs,
                               const std::vector<std::pair<std::size_t, std::size_t>>& steps) {
  std::vector<double> out;
  out.reserve(steps.size());
  for (const auto& [i, j] : steps) {
    const Eigen::Isometry3d q = pairs.reference.at(i).pose.inverse() * pairs.reference.at(j).pose;
    const Eigen::Isometry3d p = pairs.estimate.at(i).pose.inverse() * pairs.estimate.at(j).pose;
    out.push_back((q.inverse() * p).translation().norm());
  }
  return out;
}

TrajectoryEvaluation evaluate_trajectory(const Trajectory& reference, const Trajectory& estimate,
                                         const Validated<EvaluationOptions>& validated) {
  const EvaluationOptions& options = validated;
  TrajectoryEvaluation out;
  out.aligned = associate(reference, estimate, options.max_diff_s);
  if (options.alignment != Alignment::kNone) {
    std::vector<Eigen::Vector3d> from, to;
    for (std::size_t k = 0; k < out.aligned.estimate.size(); ++k) {
      from.push_back(out.aligned.estimate[k].pose.translation());
      to.push_back(out.aligned.reference[k].pose.translation());
    }
    out.alignment = umeyama_alignment(from, to, options.alignment == Alignment::kSim3);
    for (auto& pose : out.aligned.estimate) pose.pose = out.alignment.apply(pose.pose);
  }
  out.ate = ate_errors(out.aligned);
  out.ate_stats = error_stats(out.ate);
  out.rpe =
      rpe_errors(out.aligned, rpe_steps(out.aligned.estimate, options.delta, options.delta_unit));
  out.rpe_stats = error_stats(out.rpe);
  return out;
}

}  // namespace signature_slam
