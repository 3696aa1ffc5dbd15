#pragma once
// Checks of uploaded content, shared by the bundle reader (client) and the upload RPC
// (server). Every error names the offending vertex, edge or keyframe in words a person can
// act on.

#include <cstdint>
#include <string>
#include <unordered_set>

#include "core/common/status.h"
#include "core/session/session.h"

namespace exomap::core {

// Limits on what one upload may contain (the daemon's config overrides the defaults).
struct UploadLimits {
  int max_image_width = 4096;
  int max_image_height = 4096;
  int64_t max_vertices = 100000;
  int64_t max_edges = 1000000;
  int64_t max_cloud_points = 2000000;  // per keyframe
  // Plausibility of the walk itself, sized for a building: a wrong edge or pose of a
  // kilometre is refused here rather than sizing the map (and its memory) after it.
  double max_extent_m = 1000;        // of the vertices' bounding box, along any axis
  double max_path_length_m = 20000;  // summed over the vertices in time order
  double max_speed_mps = 5;          // odometry edge length / time between its vertices
};

// An odometry edge may be this much longer than max_speed_mps allows (timestamps of
// neighbouring keyframes can be equal or jitter).
inline constexpr double kEdgeLengthSlackM = 1.0;

// Longest place label accepted (characters).
inline constexpr size_t kMaxLabelLength = 64;
// Longest session name or device string accepted (bytes).
inline constexpr size_t kMaxNameLength = 256;

// True for a UUID in 8-4-4-4-12 hexadecimal form (either case).
bool IsUuid(const std::string& id);

// True for an empty label or 1..kMaxLabelLength characters of [a-z0-9_-].
bool IsValidPlaceLabel(const std::string& label);

// Checks the session's own fields: UUID id, name and device lengths, and the calibration
// (positive sizes within the limits, positive focal lengths and depth scale, finite values,
// unit-quaternion T_base_camera, non-negative stereo baseline).
Status ValidateSessionMetadata(const SessionHeader& header, const UploadLimits& limits = {});

// Checks that the walk is one a person can make in a building: the vertices' extent, the
// path length and every odometry edge's speed within the limits (loop and inter-session
// edges only within the extent). Errors name the vertex or edge and the limit's config key.
Status ValidateWalkPlausibility(const SessionHeader& header, const UploadLimits& limits);

// Checks one vertex: finite timestamp and pose, unit quaternion, valid place label.
Status ValidateVertex(const Vertex& vertex);

// Checks one edge: both ends in vertex_ids and distinct, a known kind, a finite pose with a
// unit quaternion, a finite symmetric positive-definite information matrix.
Status ValidateEdge(const Edge& edge, const std::unordered_set<int64_t>& vertex_ids);

// Checks the header alone: UUID id, sane calibration, unique vertex ids, finite values,
// unit quaternions, edges between known distinct vertices, symmetric positive-definite
// information, a known edge kind. kInvalidArgument (or kResourceExhausted) otherwise.
Status ValidateSessionHeader(const SessionHeader& header, const UploadLimits& limits = {});

// Checks one keyframe against the calibration: PNG sizes read from the PNG header before
// any decoding (so a huge image is refused cheaply), 8-bit colour, 16-bit one-channel depth,
// optional right image of the same size, finite cloud within the point limit.
Status ValidateKeyframe(const Keyframe& keyframe, const CameraCalibration& camera,
                        const UploadLimits& limits = {});

// Checks a calibration alone (as ValidateSessionMetadata does for a session's camera).
Status ValidateCalibration(const CameraCalibration& camera, const UploadLimits& limits = {});

// Checks a localization query's PNGs from their headers alone (nothing is decoded here:
// the caller decodes what it uses): the 8-bit colour image is required, the 16-bit depth and
// the right image optional, each of the camera's size within the limits. Errors start with
// `what`.
Status ValidateQueryImageHeaders(const std::string& color_png, const std::string& depth_png,
                                 const std::string& right_png, const CameraCalibration& camera,
                                 const UploadLimits& limits, const std::string& what);

// Checks a whole session: a valid header and exactly one valid keyframe per vertex.
Status ValidateSession(const Session& session, const UploadLimits& limits = {});

}  // namespace exomap::core
