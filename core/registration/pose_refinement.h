#pragma once
// Gauss-Newton refinement of a relative camera pose from 3D-2D correspondences, with the
// covariance of the solution from the Jacobian (conventions in pnp_registration.h).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/common/status.h"
#include "core/registration/camera.h"
#include "core/session/session.h"

namespace exomap::core::registration {

// The refined pose and its uncertainty.
struct PoseRefinement {
  Eigen::Isometry3d T_candidate_query = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Zero();  // right perturbation (x, y, z, rx, ry, rz)
  // Its two parts: covariance = sigma2_px * unit_pixel_covariance + depth_covariance.
  Matrix6d unit_pixel_covariance = Matrix6d::Zero();  // (J^T J)^-1: per px^2 of pixel noise
  Matrix6d depth_covariance = Matrix6d::Zero();       // the depth noise term (0 without)
  double rms_px = 0;                                  // reprojection RMS at the solution
  double sigma2_px = 0;  // pixel noise variance used in the covariance (from residuals)
  int iterations = 0;
};

// Minimises the squared query-image reprojection error of `points_candidate` (candidate
// camera frame, metres) against `pixels_query` over T_candidate_query, starting at `initial`.
// The covariance is sigma^2 (J^T J)^-1, plus, when `depth_stddev` (metres, one per point) is
// given, the first-order effect of that depth noise: H^-1 (sum s_i^2 g_i g_i^T) H^-1
// (conservative: sigma^2 from the residuals already holds part of the depth noise).
// Fails (FailedPrecondition) with fewer than 4 points or a singular system.
StatusOr<PoseRefinement> RefinePose(const std::vector<Eigen::Vector3d>& points_candidate,
                                    const std::vector<Eigen::Vector2d>& pixels_query,
                                    const PinholeCamera& query_camera,
                                    const Eigen::Isometry3d& initial, int max_iterations = 10,
                                    const std::vector<double>& depth_stddev = {});

// The adjoint mapping a right perturbation of T into one of T' = A * T * B^-1 (only B
// matters): delta' = Ad(B) * delta, in (translation, rotation) order.
Matrix6d RightPerturbationAdjoint(const Eigen::Isometry3d& B);

}  // namespace exomap::core::registration
