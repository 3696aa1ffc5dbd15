#pragma once
// What every importer takes (docs/recordings.md, "Defaults"): which frames, how keyframes
// are chosen, how the cloud is made, how gravity is checked, and where messages go.

#include <functional>
#include <string>

#include "core/common/status.h"
#include "core/session/session.h"

namespace exomap::import {

struct KeyframeOptions {
  // A frame becomes a keyframe when, since the last keyframe, the base travelled at least
  // `distance` metres, or turned at least `rotation_deg`, or `interval` seconds passed. The
  // first usable frame is always one. Defaults suit a walking person (about 1.2 m/s: a
  // keyframe every 0.3 m is about 4 a second, overlapping well for registration).
  double distance = 0.3;
  double rotation_deg = 15.0;
  double interval = 5.0;
};

struct CloudOptions {
  int stride = 2;            // back-project every stride-th pixel in each direction
  double min_depth = 0.2;    // metres
  double max_depth = 6.0;    // metres; farther depth is noisy on RGB-D and stereo
  double voxel_size = 0.05;  // metres; one point (the centroid) per occupied voxel
};

// The default odometry information when a source gives no usable covariance: standard
// deviations of sigma_t = max(0.01 m, 5% of the step's length) and
// sigma_r = max(0.5 deg, 5% of the step's rotation), information = diag(1/sigma^2).
struct OdometryNoise {
  double min_translation_sd = 0.01;
  double translation_fraction = 0.05;
  double min_rotation_sd_deg = 0.5;
  double rotation_fraction = 0.05;
};

struct GravityOptions {
  bool align = false;         // --align-gravity: rotate the session frame to gravity
  double max_tilt_deg = 3.0;  // refuse (without align) when the frame is tilted more
};

struct ImportOptions {
  std::string name;        // session name; empty: derived from the source
  std::string labels_csv;  // optional CSV of "start,end,label" time ranges (seconds)
  int first_frame = 1;     // --frames FIRST:LAST, 1-based inclusive, over the source's
  int last_frame = 0;      // frames in time order; 0 = to the end
  KeyframeOptions keyframes;
  CloudOptions cloud;
  OdometryNoise noise;
  GravityOptions gravity;
  // Lines for the user ("picked /camera/color as colour"); may be empty.
  std::function<void(const std::string&)> log;
  // Progress over the source's frames; may be empty.
  std::function<void(int done, int total)> progress;
  // Where each keyframe goes as soon as it is built and validated, in vertex order (e.g.
  // client::BundleWriter::AddKeyframe); an error stops the import. When set, the importer's
  // session holds the header only, so memory does not grow with the keyframes. Empty: the
  // session holds every keyframe.
  std::function<core::Status(const core::Keyframe&)> keyframe_sink;
};

}  // namespace exomap::import
