#pragma once
// RGB-D rendering of a world by ray casting (Embree 3, one ray per pixel, one thread),
// with a Kinect-like depth noise model.
//
// Depth noise (Nguyen, Izadi, Lovell, "Modeling Kinect Sensor Noise for Improved 3D
// Reconstruction and Tracking", 3DIMPVT 2012, axial model): sigma(z) = 0.0012 +
// 0.0019 (z - 0.4)^2 metres, z the depth along the optical axis. Depth is missing beyond
// max_range, nearer than min_range, where the ray meets the surface at more than
// max_incidence_deg from its normal, and at a random `dropout` fraction of pixels.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "core/common/status.h"
#include "core/session/session.h"
#include "sim/mesh.h"
#include "sim/texture.h"
#include "sim/world.h"

namespace exomap::sim {

// The depth sensor's imperfections.
struct DepthNoiseOptions {
  bool enabled = true;              // false: exact depth (tests of geometry)
  double min_range = 0.3;           // metres
  double max_range = 6.0;           // metres
  double max_incidence_deg = 75.0;  // beyond this grazing angle depth is missing
  double dropout = 0.01;            // fraction of valid pixels randomly missing
};

// Returns the axial depth noise standard deviation at depth z (metres).
double DepthSigma(double z);

// One rendered view.
struct RenderedView {
  cv::Mat color;       // CV_8UC3 BGR
  cv::Mat depth;       // CV_32F metres along the optical axis, noisy; 0 = missing
  cv::Mat true_depth;  // CV_32F exact depth of the first hit; 0 = no hit
  cv::Mat right;       // CV_8UC3 right stereo image; empty unless requested
};

// A world prepared for ray casting. Not copyable; cheap to render from repeatedly.
class Renderer {
 public:
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Builds the BVH and textures of a world; errors name the texture or Embree's problem.
  static core::StatusOr<std::unique_ptr<Renderer>> Create(const World& world);

  // Renders the camera at T_world_camera (optical frame: x right, y down, z forward).
  // `noise_seed` makes the depth noise reproducible. With camera.stereo_baseline > 0 and
  // `with_right`, also renders the right image (camera shifted by +baseline along x).
  RenderedView Render(const core::CameraCalibration& camera,
                      const Eigen::Isometry3d& T_world_camera, const DepthNoiseOptions& noise,
                      uint64_t noise_seed, bool with_right = false) const;

  // Casts one ray; returns the distance to the first hit or a negative value on a miss.
  double CastRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

  const Mesh& mesh() const { return mesh_; }

 private:
  Renderer() = default;
  struct Hit {
    float t = -1;
    unsigned prim = 0;
  };
  Hit Intersect(const Eigen::Vector3f& o, const Eigen::Vector3f& d) const;
  cv::Mat RenderColor(const core::CameraCalibration& camera, const Eigen::Isometry3d& T_wc,
                      cv::Mat* true_depth, cv::Mat* cos_incidence) const;

  Mesh mesh_;
  std::vector<TextureImage> textures_;  // index = World::textures index
  void* device_ = nullptr;              // RTCDevice
  void* scene_ = nullptr;               // RTCScene
};

}  // namespace exomap::sim
