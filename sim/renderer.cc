#include "sim/renderer.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <random>

namespace exomap::sim {
namespace {

const Eigen::Vector3f kLight = Eigen::Vector3f(0.3f, 0.5f, 0.8f).normalized();

RTCDevice Dev(void* p) { return static_cast<RTCDevice>(p); }
RTCScene Scn(void* p) { return static_cast<RTCScene>(p); }

}  // namespace

double DepthSigma(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }

Renderer::~Renderer() {
  if (scene_ != nullptr) rtcReleaseScene(Scn(scene_));
  if (device_ != nullptr) rtcReleaseDevice(Dev(device_));
}

core::StatusOr<std::unique_ptr<Renderer>> Renderer::Create(const World& world) {
  std::unique_ptr<Renderer> r(new Renderer());
  r->mesh_ = BuildMesh(world);
  for (const auto& t : world.textures) {
    auto tex = MakeTextureImage(t, world.base_dir);
    if (!tex.ok()) return tex.status();
    r->textures_.push_back(std::move(*tex));
  }
  if (r->mesh_.triangles.empty()) return core::InvalidArgument("the world has no surfaces");
  RTCDevice dev = rtcNewDevice("threads=1");
  if (dev == nullptr) return core::Internal("Embree: cannot create a device");
  r->device_ = dev;
  RTCScene scene = rtcNewScene(dev);
  r->scene_ = scene;
  RTCGeometry geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  const size_t nv = r->mesh_.vertices.size(), nt = r->mesh_.triangles.size();
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                         RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
  if (vb == nullptr || ib == nullptr) {
    rtcReleaseGeometry(geom);
    return core::ResourceExhausted("Embree: cannot allocate the mesh buffers");
  }
  for (size_t i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) vb[3 * i + k] = r->mesh_.vertices[i][k];
  }
  for (size_t i = 0; i < nt; ++i) {
    for (int k = 0; k < 3; ++k) ib[3 * i + k] = static_cast<unsigned>(r->mesh_.triangles[i][k]);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  if (rtcGetDeviceError(dev) != RTC_ERROR_NONE) return core::Internal("Embree: scene build failed");
  return r;
}

Renderer::Hit Renderer::Intersect(const Eigen::Vector3f& o, const Eigen::Vector3f& d) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = o.x();
  rh.ray.org_y = o.y();
  rh.ray.org_z = o.z();
  rh.ray.dir_x = d.x();
  rh.ray.dir_y = d.y();
  rh.ray.dir_z = d.z();
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(Scn(scene_), &ctx, &rh);
  Hit h;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    h.t = rh.ray.tfar;
    h.prim = rh.hit.primID;
  }
  return h;
}

double Renderer::CastRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  const Hit h = Intersect(origin.cast<float>(), direction.normalized().cast<float>());
  return h.t;
}

cv::Mat Renderer::RenderColor(const core::CameraCalibration& cam, const Eigen::Isometry3d& T_wc,
                              cv::Mat* true_depth, cv::Mat* cos_incidence) const {
  cv::Mat color(cam.height, cam.width, CV_8UC3, cv::Scalar(0, 0, 0));
  if (true_depth) *true_depth = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(0));
  if (cos_incidence) *cos_incidence = cv::Mat(cam.height, cam.width, CV_32F, cv::Scalar(0));
  const Eigen::Matrix3f R = T_wc.linear().cast<float>();
  const Eigen::Vector3f o = T_wc.translation().cast<float>();
  const float inv_f = static_cast<float>(2.0 / (cam.fx + cam.fy));
  for (int y = 0; y < cam.height; ++y) {
    auto* crow = color.ptr<cv::Vec3b>(y);
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3f ray_c((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1.0f);
      const float ray_len = ray_c.norm();
      const Eigen::Vector3f d = R * (ray_c / ray_len);
      const Hit h = Intersect(o, d);
      if (h.t < 0) continue;
      const Face& f = mesh_.faces[h.prim];
      const Eigen::Vector3f p = o + h.t * d;
      const float cos_i = std::abs(f.normal.dot(d));
      const float z = h.t / ray_len;
      if (true_depth) true_depth->at<float>(y, x) = z;
      if (cos_incidence) cos_incidence->at<float>(y, x) = cos_i;
      const Eigen::Vector3f n = f.normal.dot(d) < 0 ? f.normal : Eigen::Vector3f(-f.normal);
      const float shade = 0.6f + 0.4f * std::max(0.0f, n.dot(kLight));
      cv::Vec3f c(128, 128, 128);
      if (f.texture >= 0) {
        const Eigen::Vector3f q = p - f.origin;
        const double footprint = h.t * inv_f / std::max(cos_i, 0.2f);
        c = SampleTexture(textures_[f.texture], q.dot(f.u), q.dot(f.v), footprint, f.surface_key);
      }
      crow[x] =
          cv::Vec3b(cv::saturate_cast<uchar>(c[0] * shade), cv::saturate_cast<uchar>(c[1] * shade),
                    cv::saturate_cast<uchar>(c[2] * shade));
    }
  }
  return color;
}

RenderedView Renderer::Render(const core::CameraCalibration& camera,
                              const Eigen::Isometry3d& T_world_camera,
                              const DepthNoiseOptions& noise, uint64_t noise_seed,
                              bool with_right) const {
  RenderedView v;
  cv::Mat cos_i;
  v.color = RenderColor(camera, T_world_camera, &v.true_depth, &cos_i);
  v.depth = v.true_depth.clone();
  std::mt19937_64 rng(noise_seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double cos_max = std::cos(noise.max_incidence_deg * M_PI / 180.0);
  if (noise.enabled) {
    for (int y = 0; y < v.depth.rows; ++y) {
      auto* row = v.depth.ptr<float>(y);
      const auto* crow = cos_i.ptr<float>(y);
      for (int x = 0; x < v.depth.cols; ++x) {
        const double z = row[x];
        const double g = gauss(rng), u = uni(rng);  // drawn for every pixel: stable streams
        if (z <= 0) continue;
        if (z > noise.max_range || z < noise.min_range || crow[x] < cos_max || u < noise.dropout) {
          row[x] = 0;
          continue;
        }
        row[x] = static_cast<float>(z + DepthSigma(z) * g);
      }
    }
  }
  if (with_right && camera.stereo_baseline > 0) {
    Eigen::Isometry3d T_wr = T_world_camera;
    T_wr.translation() += T_world_camera.linear() * Eigen::Vector3d(camera.stereo_baseline, 0, 0);
    v.right = RenderColor(camera, T_wr, nullptr, nullptr);
  }
  return v;
}

}  // namespace exomap::sim
