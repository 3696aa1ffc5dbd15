#include "core/eval/change_metrics.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/eval/point_index.h"

namespace exomap::core {
namespace {

// Distances and counts of one kind, before they become ratios.
struct Tally {
  ChangeScores scores;
  double detected_distance_sum = 0, gt_distance_sum = 0;
};

// Counts the unchanged points inside the region lying within τ of a ground-truth change
// (`gt_index` indexes the ground-truth points of this kind).
size_t CountFalseNegatives(const std::vector<Eigen::Vector3f>& unchanged,
                           const PointIndex& gt_index, const PointIndex& region,
                           const ChangeEvalOptions& options) {
  size_t count = 0;
  for (const auto& u : unchanged) {
    if (region.AnyWithin(u, options.region_margin) && gt_index.AnyWithin(u, options.threshold))
      ++count;
  }
  return count;
}

// Scores one kind of change; `unchanged` (may be null) are the map points not reported as it.
Tally Score(const std::vector<Eigen::Vector3f>& detected, const std::vector<Eigen::Vector3f>& gt,
            const std::vector<Eigen::Vector3f>* unchanged, const PointIndex& region,
            const ChangeEvalOptions& options) {
  Tally tally;
  ChangeScores& s = tally.scores;
  std::vector<Eigen::Vector3f> in_region;
  for (const auto& d : detected) {
    if (region.AnyWithin(d, options.region_margin)) {
      in_region.push_back(d);
    } else {
      ++s.outside_region;
    }
  }
  s.detected = in_region.size();
  s.ground_truth = gt.size();
  if (!gt.empty()) {
    const PointIndex gt_index(gt);
    for (const auto& d : in_region) {
      const double dist = gt_index.NearestDistance(d);
      tally.detected_distance_sum += dist;
      if (dist <= options.threshold) ++s.true_positives;
    }
    if (unchanged != nullptr)
      s.false_negatives = CountFalseNegatives(*unchanged, gt_index, region, options);
  }
  if (!in_region.empty()) {
    const PointIndex detected_index(in_region);
    for (const auto& g : gt) {
      const double dist = detected_index.NearestDistance(g);
      tally.gt_distance_sum += dist;
      if (dist <= options.threshold) ++s.recalled;
    }
  }
  return tally;
}

// Fills the ratios of a tally's counts; recall over the map's points when they were given.
ChangeScores Finish(const Tally& tally, bool recall_over_map_points) {
  ChangeScores s = tally.scores;
  s.precision = s.detected ? double(s.true_positives) / double(s.detected) : 0;
  s.coverage = s.ground_truth ? double(s.recalled) / double(s.ground_truth) : 0;
  const size_t classified = s.true_positives + s.false_negatives;
  s.recall = !recall_over_map_points ? s.coverage
             : classified            ? double(s.true_positives) / double(classified)
                                     : 0;
  s.f_score =
      s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
  s.chamfer = s.detected && s.ground_truth
                  ? 0.5 * (tally.detected_distance_sum / double(s.detected) +
                           tally.gt_distance_sum / double(s.ground_truth))
                  : std::numeric_limits<double>::quiet_NaN();
  return s;
}

Tally Pool(const Tally& a, const Tally& b) {
  Tally t;
  t.scores.detected = a.scores.detected + b.scores.detected;
  t.scores.outside_region = a.scores.outside_region + b.scores.outside_region;
  t.scores.true_positives = a.scores.true_positives + b.scores.true_positives;
  t.scores.ground_truth = a.scores.ground_truth + b.scores.ground_truth;
  t.scores.recalled = a.scores.recalled + b.scores.recalled;
  t.scores.false_negatives = a.scores.false_negatives + b.scores.false_negatives;
  t.detected_distance_sum = a.detected_distance_sum + b.detected_distance_sum;
  t.gt_distance_sum = a.gt_distance_sum + b.gt_distance_sum;
  return t;
}

}  // namespace

Status ChangeEvalOptions::Validate() const {
  if (!(threshold > 0)) return InvalidArgument("the association threshold must be positive");
  if (!(region_margin >= threshold))
    return InvalidArgument("the region margin must be at least the association threshold");
  return Status::Ok();
}

StatusOr<ChangeEvalResult> EvaluateChanges(const std::vector<Eigen::Vector3f>& detected_added,
                                           const std::vector<Eigen::Vector3f>& detected_removed,
                                           const std::vector<Eigen::Vector3f>& gt_points,
                                           const std::vector<int32_t>& gt_labels,
                                           const ChangeEvalOptions& options,
                                           const UnchangedPoints* unchanged) {
  EXOMAP_RETURN_IF_ERROR(options.Validate());
  if (gt_labels.size() != gt_points.size()) {
    return InvalidArgument("ground truth has " + std::to_string(gt_points.size()) + " points but " +
                           std::to_string(gt_labels.size()) +
                           " labels (changes.ply needs a label per point)");
  }
  std::vector<Eigen::Vector3f> gt_added, gt_removed;
  for (size_t i = 0; i < gt_points.size(); ++i) {
    if (gt_labels[i] == kGroundTruthAdded) {
      gt_added.push_back(gt_points[i]);
    } else if (gt_labels[i] == kGroundTruthRemoved) {
      gt_removed.push_back(gt_points[i]);
    } else {
      return InvalidArgument("ground-truth point " + std::to_string(i) + " has label " +
                             std::to_string(gt_labels[i]) + " (1 = added, 2 = removed)");
    }
  }
  const PointIndex region(gt_points);
  const Tally added =
      Score(detected_added, gt_added, unchanged ? &unchanged->after : nullptr, region, options);
  const Tally removed =
      Score(detected_removed, gt_removed, unchanged ? &unchanged->before : nullptr, region, options);
  const bool over_map = unchanged != nullptr;
  return ChangeEvalResult{Finish(added, over_map), Finish(removed, over_map),
                          Finish(Pool(added, removed), over_map), over_map};
}

std::vector<Eigen::Vector3f> PointsNotIn(const std::vector<Eigen::Vector3f>& map,
                                         const std::vector<Eigen::Vector3f>& changed,
                                         double tolerance) {
  if (changed.empty()) return map;
  const PointIndex index(changed);
  std::vector<Eigen::Vector3f> kept;
  for (const auto& p : map) {
    if (!index.AnyWithin(p, tolerance)) kept.push_back(p);
  }
  return kept;
}

}  // namespace exomap::core
