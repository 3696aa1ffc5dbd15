#include "core/registration/pose_refinement.h"

#include <Eigen/Dense>
#include <cmath>

namespace exomap::core::registration {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// Normal equations of the reprojection residuals at T (T = T_candidate_query).
struct Linearisation {
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> Jtr = Eigen::Matrix<double, 6, 1>::Zero();
  double cost = 0;  // sum of squared residuals
  int used = 0;     // points in front of the query camera
};

// Residual r = project(E^-1 * T^-1 * X) - u with E = (Exp(rot), trans) the perturbation;
// at E = I: d(X_q)/d(trans) = -I, d(X_q)/d(rot) = [X_q]x.
Linearisation Linearise(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<Eigen::Vector2d>& pixels, const PinholeCamera& cam,
                        const Eigen::Isometry3d& T) {
  Linearisation lin;
  const Eigen::Isometry3d T_query_candidate = T.inverse();
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d y = T_query_candidate * points[i];
    if (y.z() <= 1e-6) continue;
    const Eigen::Vector2d r = cam.Project(y) - pixels[i];
    const double iz = 1.0 / y.z();
    Eigen::Matrix<double, 2, 3> jp;
    jp << cam.fx * iz, 0, -cam.fx * y.x() * iz * iz, 0, cam.fy * iz, -cam.fy * y.y() * iz * iz;
    Eigen::Matrix<double, 3, 6> jx;
    jx << -Eigen::Matrix3d::Identity(), Skew(y);
    const Eigen::Matrix<double, 2, 6> j = jp * jx;
    lin.JtJ.noalias() += j.transpose() * j;
    lin.Jtr.noalias() += j.transpose() * r;
    lin.cost += r.squaredNorm();
    ++lin.used;
  }
  return lin;
}

// Sum over points of s_i^2 g g^T, g = J_i^T * d(r_i)/d(depth_i): how depth noise of the
// candidate points moves the Gauss-Newton solution (first order).
Matrix6d DepthNoiseTerm(const std::vector<Eigen::Vector3d>& points, const PinholeCamera& cam,
                        const Eigen::Isometry3d& T, const std::vector<double>& depth_stddev) {
  Matrix6d sum = Matrix6d::Zero();
  const Eigen::Isometry3d T_qc = T.inverse();
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d y = T_qc * points[i];
    if (y.z() <= 1e-6 || points[i].z() <= 1e-6 || !(depth_stddev[i] > 0)) continue;
    const double iz = 1.0 / y.z();
    Eigen::Matrix<double, 2, 3> jp;
    jp << cam.fx * iz, 0, -cam.fx * y.x() * iz * iz, 0, cam.fy * iz, -cam.fy * y.y() * iz * iz;
    Eigen::Matrix<double, 3, 6> jx;
    jx << -Eigen::Matrix3d::Identity(), Skew(y);
    const Eigen::Vector2d b = jp * (T_qc.rotation() * (points[i] / points[i].z()));
    const Eigen::Matrix<double, 6, 1> g = (jp * jx).transpose() * b;
    sum.noalias() += depth_stddev[i] * depth_stddev[i] * g * g.transpose();
  }
  return sum;
}

Eigen::Isometry3d Perturb(const Eigen::Isometry3d& T, const Eigen::Matrix<double, 6, 1>& d) {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d rot = d.tail<3>();
  if (rot.norm() > 0) e.linear() = Eigen::AngleAxisd(rot.norm(), rot.normalized()).matrix();
  e.translation() = d.head<3>();
  Eigen::Isometry3d out = T * e;
  // Re-orthonormalise so rounding does not accumulate over iterations.
  out.linear() = Eigen::Quaterniond(out.rotation()).normalized().toRotationMatrix();
  return out;
}

}  // namespace

StatusOr<PoseRefinement> RefinePose(const std::vector<Eigen::Vector3d>& points_candidate,
                                    const std::vector<Eigen::Vector2d>& pixels_query,
                                    const PinholeCamera& query_camera,
                                    const Eigen::Isometry3d& initial, int max_iterations,
                                    const std::vector<double>& depth_stddev) {
  if (points_candidate.size() != pixels_query.size() ||
      (!depth_stddev.empty() && depth_stddev.size() != points_candidate.size())) {
    return InvalidArgument("pose refinement: points, pixels and depth stddevs differ in count");
  }
  if (points_candidate.size() < 4) {
    return FailedPrecondition("pose refinement: fewer than 4 correspondences");
  }
  PoseRefinement out;
  out.T_candidate_query = initial;
  Linearisation lin = Linearise(points_candidate, pixels_query, query_camera, initial);
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::LDLT<Matrix6d> ldlt(lin.JtJ);
    if (ldlt.info() != Eigen::Success) break;
    const Eigen::Matrix<double, 6, 1> step = ldlt.solve(-lin.Jtr);
    if (!step.allFinite()) break;
    const Eigen::Isometry3d next = Perturb(out.T_candidate_query, step);
    const Linearisation next_lin = Linearise(points_candidate, pixels_query, query_camera, next);
    if (next_lin.used < lin.used || next_lin.cost > lin.cost) break;  // no progress
    out.T_candidate_query = next;
    lin = next_lin;
    out.iterations = it + 1;
    if (step.norm() < 1e-10) break;
  }
  if (lin.used < 4) return FailedPrecondition("pose refinement: points behind the query camera");
  out.rms_px = std::sqrt(lin.cost / lin.used);
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(lin.JtJ);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(5))) {
    return FailedPrecondition("pose refinement: the pose is not constrained (singular Jacobian)");
  }
  const Matrix6d h_inv = lin.JtJ.inverse();
  Matrix6d depth_term = Matrix6d::Zero();
  if (!depth_stddev.empty()) {
    depth_term =
        DepthNoiseTerm(points_candidate, query_camera, out.T_candidate_query, depth_stddev);
  }
  // Pixel noise from the residuals, floored so a perfect fit still gives a usable
  // information. Depth noise also shows in the residuals, so with a depth term the
  // covariance errs on the large side.
  const double sigma2 = std::max(lin.cost / std::max(1, 2 * lin.used - 6), 1e-4);
  out.sigma2_px = sigma2;
  out.unit_pixel_covariance = 0.5 * (h_inv + h_inv.transpose());
  out.depth_covariance = h_inv * depth_term * h_inv;
  out.depth_covariance = 0.5 * (out.depth_covariance + out.depth_covariance.transpose()).eval();
  out.covariance = sigma2 * out.unit_pixel_covariance + out.depth_covariance;
  return out;
}

Matrix6d RightPerturbationAdjoint(const Eigen::Isometry3d& B) {
  const Eigen::Matrix3d R = B.rotation();
  Matrix6d ad = Matrix6d::Zero();
  ad.topLeftCorner<3, 3>() = R;
  ad.topRightCorner<3, 3>() = Skew(B.translation()) * R;
  ad.bottomRightCorner<3, 3>() = R;
  return ad;
}

}  // namespace exomap::core::registration
