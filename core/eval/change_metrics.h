#pragma once
// Change-detection accuracy against labelled ground truth, as in the paper's Table II
// (Sec. IV-B): detections are scored as a classification with a 5 cm association threshold,
// restricted to the regions that truly changed.
//
// With D the detected change points of one kind (added or removed), G the ground-truth
// change points of the same kind, τ the threshold and R the region within `region_margin`
// of any ground-truth change point (of either kind):
//   TP = |{d ∈ D ∩ R : dist(d, G) ≤ τ}|,  FP = |D ∩ R| − TP          (precision = TP / |D ∩ R|)
//   recalled = |{g ∈ G : dist(g, D) ≤ τ}|                             (recall = recalled / |G|)
//   F = 2 P R / (P + R)
//   Chamfer = ½ (mean_{d ∈ D∩R} dist(d, G) + mean_{g ∈ G} dist(g, D))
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
  size_t ground_truth = 0;                        // ground-truth points
  size_t recalled = 0;                            // ground-truth points with a detection within τ
  double precision = 0, recall = 0, f_score = 0;  // 0 when undefined (nothing to score)
  double chamfer = 0;                             // metres; NaN when either side is empty
};

struct ChangeEvalResult {
  ChangeScores added, removed, all;
};

// Labels of ground-truth change points (as the simulator writes them in changes.ply).
inline constexpr int32_t kGroundTruthAdded = 1;
inline constexpr int32_t kGroundTruthRemoved = 2;

// Scores detected added/removed points against ground truth points labelled
// kGroundTruthAdded/kGroundTruthRemoved (all in one frame). InvalidArgument when the labels
// and points differ in length, a label is unknown, or the options are out of range.
StatusOr<ChangeEvalResult> EvaluateChanges(const std::vector<Eigen::Vector3f>& detected_added,
                                           const std::vector<Eigen::Vector3f>& detected_removed,
                                           const std::vector<Eigen::Vector3f>& gt_points,
                                           const std::vector<int32_t>& gt_labels,
                                           const ChangeEvalOptions& options = {});

}  // namespace exomap::core
