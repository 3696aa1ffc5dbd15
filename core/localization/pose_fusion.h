#pragma once
// Fusing pose hypotheses into one answer (the consensus step of Localize and TrackSession):
// every accepted registration of a query keyframe against a map keyframe proposes where the
// exoskeleton's odometry frame lies in the map frame (T_map_odom). Hypotheses that agree
// form a cluster; the best-supported cluster is fused by a weighted least-squares mean on
// SE(3), and a rival cluster of comparable support makes the answer ambiguous.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/session/session.h"

namespace exomap::core::localization {

// One registration of query keyframe `query_index` against map keyframe
// (session_id, vertex_id), expressed as T_map_odom.
struct PoseHypothesis {
  int query_index = 0;
  std::string session_id;
  int64_t vertex_id = 0;
  Eigen::Isometry3d T_map_odom = Eigen::Isometry3d::Identity();
  // Of a right perturbation of T_map_odom, ordered (x, y, z, rx, ry, rz).
  Matrix6d covariance = Matrix6d::Identity();
  int inliers = 0;
  // Where the query keyframe was in the odometry frame.
  Eigen::Vector3d odom_position = Eigen::Vector3d::Zero();
  // Straight-line odometry distance (metres) from this hypothesis's query keyframe to the
  // newest one: the odometry between them has drifted by up to this much times the
  // options' drift rates, which widens the agreement gate and the covariance.
  double distance_to_newest = 0;
};

// When hypotheses agree, and how much agreement an answer needs.
struct FusionOptions {
  double agree_translation = 0.25;  // metres between two hypotheses' T_map_odom
  double agree_rotation = 0.052;    // radians (3 degrees)
  // Odometry drift per metre travelled (1 sigma): translation (metres) and rotation
  // (radians). A hypothesis from a keyframe d metres before the newest gets their d-fold
  // added to its covariance and to the agreement gate, so the newest keyframe's own
  // registrations weigh most in the answer's pose.
  double drift_per_metre = 0.02;
  double rotation_drift_per_metre = 0.005;
  // A cluster is an answer when it holds at least min_agreeing hypotheses, or a single one
  // with at least strong_inliers inliers.
  int min_agreeing = 2;
  int strong_inliers = 80;
  // With several query keyframes, the cluster must hold hypotheses from at least this many
  // of them (capped by the number of keyframes that were queried).
  int min_keyframes = 2;
  // A rival cluster (no hypothesis in common with the best) whose inlier sum reaches this
  // fraction of the best one's makes the answer ambiguous.
  double ambiguity_ratio = 0.5;

  Status Validate() const;
};

// Why fusion gave no answer.
enum class FusionFailure { kNone, kNoHypotheses, kTooLittleSupport, kAmbiguous };

// The fused answer, or why there is none.
struct FusedPose {
  FusionFailure failure = FusionFailure::kNoHypotheses;
  std::string reason;  // for a person; empty on success
  Eigen::Isometry3d T_map_odom = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Zero();  // of a right perturbation of T_map_odom
  std::vector<int> members;                // indices into the hypotheses, best cluster
  int inliers = 0;                         // summed over the members
  bool ok() const { return failure == FusionFailure::kNone; }
};

// True when a and b are within the options' agreement gate of each other, widened by the
// odometry drift over `distance` metres.
bool Agree(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const FusionOptions& options,
           double distance = 0);

// Clusters the hypotheses around the one most others agree with (ties: most inliers) and
// fuses that cluster. `keyframes_queried` is how many query keyframes produced hypotheses
// or were tried (for min_keyframes).
FusedPose FuseHypotheses(const std::vector<PoseHypothesis>& hypotheses, int keyframes_queried,
                         const FusionOptions& options = {});

// The information-weighted mean of poses on SE(3) (a few Gauss-Newton steps from the first)
// and its covariance (the inverse of the summed information). Poses must not be empty.
void WeightedMean(const std::vector<Eigen::Isometry3d>& poses,
                  const std::vector<Matrix6d>& covariances, Eigen::Isometry3d* mean,
                  Matrix6d* covariance);

}  // namespace exomap::core::localization
