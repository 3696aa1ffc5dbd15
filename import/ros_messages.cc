#include "import/ros_messages.h"

#include "import/cdr_reader.h"

namespace exomap::import {
namespace {

CdrReader ReaderOf(const std::string& cdr) {
  return CdrReader(reinterpret_cast<const uint8_t*>(cdr.data()), cdr.size());
}

RosHeader ReadHeader(CdrReader& r) {
  RosHeader h;
  h.sec = r.I32("header.stamp.sec");
  h.nanosec = r.U32("header.stamp.nanosec");
  h.frame_id = r.String("header.frame_id");
  return h;
}

Eigen::Vector3d ReadVector3(CdrReader& r, const char* field) {
  double x = r.F64(field), y = r.F64(field), z = r.F64(field);
  return {x, y, z};
}

// geometry_msgs/Quaternion (x, y, z, w), normalised; a zero quaternion fails the reader.
Eigen::Quaterniond ReadQuaternion(CdrReader& r, const char* field, core::Status* problem) {
  double x = r.F64(field), y = r.F64(field), z = r.F64(field), w = r.F64(field);
  Eigen::Quaterniond q(w, x, y, z);
  if (r.ok() && !(q.norm() > 1e-6)) {
    *problem = core::InvalidArgument(std::string("field ") + field + ": zero-length quaternion");
    return Eigen::Quaterniond::Identity();
  }
  return r.ok() ? q.normalized() : Eigen::Quaterniond::Identity();
}

RosTransform ReadTransform(CdrReader& r, const char* translation, const char* rotation,
                           core::Status* problem) {
  RosTransform t;
  t.translation = ReadVector3(r, translation);
  t.rotation = ReadQuaternion(r, rotation, problem);
  return t;
}

// The reader's error, else `problem`, else OK.
core::Status Outcome(const CdrReader& r, const core::Status& problem) {
  return r.ok() ? problem : r.status();
}

}  // namespace

Eigen::Isometry3d RosTransform::ToIsometry() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation.toRotationMatrix();
  T.translation() = translation;
  return T;
}

core::StatusOr<RosHeader> DecodeLeadingHeader(const std::string& cdr) {
  CdrReader r = ReaderOf(cdr);
  RosHeader h = ReadHeader(r);
  if (!r.ok()) return r.status();
  return h;
}

core::StatusOr<RosImage> DecodeImage(const std::string& cdr) {
  CdrReader r = ReaderOf(cdr);
  RosImage m;
  m.header = ReadHeader(r);
  m.height = r.U32("height");
  m.width = r.U32("width");
  m.encoding = r.String("encoding");
  m.is_bigendian = r.U8("is_bigendian") != 0;
  m.step = r.U32("step");
  m.data = r.Bytes("data", r.SequenceLength("data", 1));
  if (!r.ok()) return r.status();
  if (uint64_t{m.step} * m.height != m.data.size()) {
    return core::InvalidArgument("CDR: field data: " + std::to_string(m.data.size()) +
                                 " bytes, but step " + std::to_string(m.step) + " x height " +
                                 std::to_string(m.height) + " needs " +
                                 std::to_string(uint64_t{m.step} * m.height));
  }
  return m;
}

core::StatusOr<RosCameraInfo> DecodeCameraInfo(const std::string& cdr) {
  CdrReader r = ReaderOf(cdr);
  RosCameraInfo m;
  m.header = ReadHeader(r);
  m.height = r.U32("height");
  m.width = r.U32("width");
  m.distortion_model = r.String("distortion_model");
  m.d.resize(r.SequenceLength("d", 8));
  r.F64Array("d", m.d.data(), m.d.size());
  r.F64Array("k", m.k.data(), 9);
  r.F64Array("r", m.r.data(), 9);
  r.F64Array("p", m.p.data(), 12);
  r.U32("binning_x");
  r.U32("binning_y");
  for (const char* f : {"roi.x_offset", "roi.y_offset", "roi.height", "roi.width"}) r.U32(f);
  r.Bool("roi.do_rectify");
  if (!r.ok()) return r.status();
  return m;
}

core::StatusOr<RosOdometry> DecodeOdometry(const std::string& cdr) {
  CdrReader r = ReaderOf(cdr);
  core::Status problem;
  RosOdometry m;
  m.header = ReadHeader(r);
  m.child_frame_id = r.String("child_frame_id");
  m.pose = ReadTransform(r, "pose.pose.position", "pose.pose.orientation", &problem);
  r.F64Array("pose.covariance", m.pose_covariance.data(), 36);
  ReadVector3(r, "twist.twist.linear");
  ReadVector3(r, "twist.twist.angular");
  double twist_covariance[36];
  r.F64Array("twist.covariance", twist_covariance, 36);
  EXOMAP_RETURN_IF_ERROR(Outcome(r, problem));
  return m;
}

core::StatusOr<RosTfMessage> DecodeTfMessage(const std::string& cdr) {
  CdrReader r = ReaderOf(cdr);
  core::Status problem;
  RosTfMessage m;
  // Each TransformStamped takes at least 4+4+4 (header) + 4 (child) + 56 (transform) bytes.
  const uint32_t n = r.SequenceLength("transforms", 72);
  for (uint32_t i = 0; i < n && r.ok(); ++i) {
    RosTransformStamped t;
    t.header = ReadHeader(r);
    t.child_frame_id = r.String("transforms.child_frame_id");
    t.transform = ReadTransform(r, "transforms.transform.translation",
                                "transforms.transform.rotation", &problem);
    m.transforms.push_back(std::move(t));
  }
  EXOMAP_RETURN_IF_ERROR(Outcome(r, problem));
  return m;
}

core::StatusOr<RosImu> DecodeImu(const std::string& cdr) {
  CdrReader r = ReaderOf(cdr);
  core::Status problem;
  RosImu m;
  double covariance[9];
  m.header = ReadHeader(r);
  // An IMU without orientation sends all zeros with covariance[0] = -1: not an error.
  double x = r.F64("orientation"), y = r.F64("orientation"), z = r.F64("orientation"),
         w = r.F64("orientation");
  Eigen::Quaterniond q(w, x, y, z);
  m.orientation = q.norm() > 1e-6 ? q.normalized() : Eigen::Quaterniond::Identity();
  r.F64Array("orientation_covariance", covariance, 9);
  m.angular_velocity = ReadVector3(r, "angular_velocity");
  r.F64Array("angular_velocity_covariance", covariance, 9);
  m.linear_acceleration = ReadVector3(r, "linear_acceleration");
  r.F64Array("linear_acceleration_covariance", covariance, 9);
  EXOMAP_RETURN_IF_ERROR(Outcome(r, problem));
  return m;
}

}  // namespace exomap::import
