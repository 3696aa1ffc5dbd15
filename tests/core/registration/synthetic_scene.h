#pragma once
// Test helper: a textured plane seen by pinhole cameras, rendered exactly by homography,
// with the true depth map and poses. Shared by the registration tests and benchmark.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "core/registration/camera.h"

namespace exomap::core::registration::testing {

// A random texture with structure at several scales (blobs, lines, noise).
inline cv::Mat RandomTexture(int size, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat coarse(size / 16, size / 16, CV_8U);
  rng.fill(coarse, cv::RNG::UNIFORM, 0, 256);
  cv::Mat tex;
  cv::resize(coarse, tex, cv::Size(size, size), 0, 0, cv::INTER_CUBIC);
  for (int i = 0; i < size / 4; ++i) {
    const cv::Point c(rng.uniform(0, size), rng.uniform(0, size));
    const int grey = rng.uniform(0, 256);
    if (i % 3 == 0) {
      cv::circle(tex, c, rng.uniform(3, std::max(4, size / 30)), grey, cv::FILLED, cv::LINE_AA);
    } else if (i % 3 == 1) {
      cv::rectangle(tex, c,
                    c + cv::Point(rng.uniform(4, std::max(5, size / 25)),
                                  rng.uniform(4, std::max(5, size / 25))),
                    grey, cv::FILLED);
    } else {
      cv::line(tex, c, c + cv::Point(rng.uniform(-40, 40), rng.uniform(-40, 40)), grey, 2,
               cv::LINE_AA);
    }
  }
  cv::GaussianBlur(tex, tex, cv::Size(3, 3), 0.8);
  return tex;
}

// The plane n . X = d in the reference (candidate) camera frame, textured over a square of
// side `extent` metres centred at `centre`.
struct TexturedPlane {
  cv::Mat texture;
  Eigen::Vector3d centre{0, 0, 2.5};
  Eigen::Vector3d axis_s{1, 0, 0};  // texture columns direction (unit)
  Eigen::Vector3d axis_t{0, 1, 0};  // texture rows direction (unit)
  double extent = 4.0;

  Eigen::Vector3d Normal() const { return axis_s.cross(axis_t).normalized(); }
};

// A 6 m plane of RandomTexture(1536, seed) 2.5 m ahead, tilted about both image axes, as
// the registration tests see it.
inline TexturedPlane TiltedPlane(uint64_t seed) {
  TexturedPlane plane;
  plane.texture = RandomTexture(1536, seed);
  plane.extent = 6.0;
  plane.axis_s = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitX();
  plane.axis_t = Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitY();
  plane.axis_t = (plane.axis_t - plane.axis_t.dot(plane.axis_s) * plane.axis_s).normalized();
  return plane;
}

// A 752x480 camera like EuRoC's rectified left camera.
inline PinholeCamera TestCamera() {
  PinholeCamera c;
  c.fx = c.fy = 440.0;
  c.cx = 376.0;
  c.cy = 240.0;
  c.width = 752;
  c.height = 480;
  return c;
}

// Renders the plane seen from a camera at pose T_ref_camera (camera in the reference frame).
inline cv::Mat Render(const TexturedPlane& plane, const PinholeCamera& cam,
                      const Eigen::Isometry3d& T_ref_camera) {
  const Eigen::Isometry3d T_cam_ref = T_ref_camera.inverse();
  const Eigen::Matrix3d R = T_cam_ref.rotation();
  const double m = plane.extent / plane.texture.cols;  // metres per texel
  const double half = plane.texture.cols / 2.0;
  Eigen::Matrix3d A;  // texel (col, row, 1) -> point on plane, reference frame
  A.col(0) = plane.axis_s * m;
  A.col(1) = plane.axis_t * m;
  A.col(2) = plane.centre - half * m * (plane.axis_s + plane.axis_t);
  Eigen::Matrix3d M;  // texel -> camera-frame point (homogeneous in texel coords)
  M.col(0) = R * A.col(0);
  M.col(1) = R * A.col(1);
  M.col(2) = R * A.col(2) + T_cam_ref.translation();
  Eigen::Matrix3d K;
  K << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
  const Eigen::Matrix3d H = K * M;
  cv::Mat Hcv;
  cv::eigen2cv(H, Hcv);
  cv::Mat image;
  cv::warpPerspective(plane.texture, image, Hcv, cv::Size(cam.width, cam.height), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  return image;
}

// The true depth (CV_32F metres, 0 off the texture) of the plane in the reference camera.
inline cv::Mat RenderDepth(const TexturedPlane& plane, const PinholeCamera& cam) {
  cv::Mat depth = cv::Mat::zeros(cam.height, cam.width, CV_32F);
  const Eigen::Vector3d n = plane.Normal();
  const double d = n.dot(plane.centre);
  const double half = plane.extent / 2;
  for (int r = 0; r < cam.height; ++r) {
    for (int c = 0; c < cam.width; ++c) {
      const Eigen::Vector3d ray((c - cam.cx) / cam.fx, (r - cam.cy) / cam.fy, 1.0);
      const double denom = n.dot(ray);
      if (std::abs(denom) < 1e-9) continue;
      const Eigen::Vector3d p = ray * (d / denom);
      const Eigen::Vector3d q = p - plane.centre;
      if (p.z() > 0 && std::abs(q.dot(plane.axis_s)) < half && std::abs(q.dot(plane.axis_t)) < half)
        depth.at<float>(r, c) = static_cast<float>(p.z());
    }
  }
  return depth;
}

// A rigid motion from a translation and an axis-angle rotation in degrees.
inline Eigen::Isometry3d MakePose(const Eigen::Vector3d& t, const Eigen::Vector3d& axis,
                                  double degrees) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()).matrix();
  T.translation() = t;
  return T;
}

// Translation error (metres) and rotation error (degrees) between two poses.
inline std::pair<double, double> PoseError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Isometry3d e = a.inverse() * b;
  return {(a.translation() - b.translation()).norm(),
          Eigen::AngleAxisd(e.rotation()).angle() * 180.0 / M_PI};
}

}  // namespace exomap::core::registration::testing
