#pragma once
// Change-detection accuracy against labelled ground truth, as in the paper's Table II
// (Sec. IV-B): detections are scored as a classification with a 5 cm association threshold,
// restricted to the regions that truly changed.
//
// With D the detected change points of one kind (added or removed), G the ground-truth
// change points of the same kind, τ the threshold and R the region within `region_margin`
// of any ground-truth change point (of either kind):
//   TP = |{d ∈ D ∩ R : dist(d, G) ≤ τ}|,  FP = |D ∩ R| − TP          (precision = TP / |D ∩ R|)
//   F = 2 P R / (P + R)
//   Chamfer = ½ (mean_{d ∈ D∩R} dist(d, G) + mean_{g ∈ G} dist(g, D))
// Recall follows the paper's classification of the map's points: with U the map points that
// were NOT reported as this kind of change (the prior map minus the removed points for
// "removed", the current map minus the added points for "added"),
//   FN = |{u ∈ U ∩ R : dist(u, G) ≤ τ}|                               (recall = TP / (TP + FN))
// so a changed surface that no session observed is neither found nor missed. Without U the
// recall falls back to `coverage`, which counts every ground-truth point:
//   coverage = |{g ∈ G : dist(g, D) ≤ τ}| / |G|
// Detections outside R (misalignment clean-up, sensor noise far from any real change) are
// counted in `outside_region` but do not enter the scores, as in the paper. The "all" row
// pools both kinds (sums of the counts, Chamfer over the pooled distances).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/common/status.h"

namespace exomap::core {

// Settings of a change evaluation.
struct ChangeEvalOptions {
  double threshold = 0.05;     // metres: association distance τ (paper: 5 cm)
  double region_margin = 0.3;  // metres around ground-truth changes that form the region R
  // Returns ok, or kInvalidArgument naming the setting out of range.
  Status Validate() const;
};

// Scores of one kind of change (or both pooled).
struct ChangeScores {
  size_t detected = 0;        // detections inside the region
  size_t outside_region = 0;  // detections ignored because they lie outside it
  size_t true_positives = 0;
  size_t ground_truth = 0;     // ground-truth points
  size_t recalled = 0;         // ground-truth points with a detection within τ
  size_t false_negatives = 0;  // unchanged map points within τ of a ground-truth change
  double precision = 0, recall = 0, f_score = 0;  // 0 when undefined (nothing to score)
  double coverage = 0;                            // recalled / ground_truth
  double chamfer = 0;                             // metres; NaN when either side is empty
};

struct ChangeEvalResult {
  ChangeScores added, removed, all;
  // True when recall is TP / (TP + FN) over the map's points (UnchangedPoints were given);
  // false when it is the coverage of all ground-truth points.
  bool recall_over_map_points = false;
};

// The map points that were classified as unchanged, in the frame of the detections.
struct UnchangedPoints {
  std::vector<Eigen::Vector3f> before;  // the prior map's points not reported removed
  std::vector<Eigen::Vector3f> after;   // the current map's points not reported added
};

// Labels of ground-truth change points (as the simulator writes them in changes.ply).
inline constexpr int32_t kGroundTruthAdded = 1;
inline constexpr int32_t kGroundTruthRemoved = 2;

// Scores detected added/removed points against ground truth points labelled
// kGroundTruthAdded/kGroundTruthRemoved (all in one frame), with the paper's recall when
// `unchanged` is given. InvalidArgument when the labels and points differ in length, a
// label is unknown, or the options are out of range.
StatusOr<ChangeEvalResult> EvaluateChanges(const std::vector<Eigen::Vector3f>& detected_added,
                                           const std::vector<Eigen::Vector3f>& detected_removed,
                                           const std::vector<Eigen::Vector3f>& gt_points,
                                           const std::vector<int32_t>& gt_labels,
                                           const ChangeEvalOptions& options = {},
                                           const UnchangedPoints* unchanged = nullptr);

// The points of `map` that are not within `tolerance` of any point of `changed`: the map's
// unchanged part when `changed` was taken from it (voxel centres coincide exactly).
std::vector<Eigen::Vector3f> PointsNotIn(const std::vector<Eigen::Vector3f>& map,
                                         const std::vector<Eigen::Vector3f>& changed,
                                         double tolerance = 1e-3);

}  // namespace exomap::core
