#include "client/cli/import_command.h"

#include <unistd.h>

#include <iostream>
#include <memory>

#include "client/bundle/bundle.h"
#include "client/cli/cli_errors.h"
#include "import/importers.h"

namespace exomap::client {
namespace {

struct ImportArgs {
  std::string source;  // the bag, the dataset folder
  std::string out;
  std::string frames;  // FIRST:LAST
  import::ImportOptions options;
  import::Rosbag2Options rosbag2;
  import::TumRgbdOptions tum;
  import::EurocOptions euroc;
  import::FramesOptions frames_source;
};

// Parses FIRST:LAST (1-based, inclusive; LAST may be empty for "to the end") into
// o->first_frame and o->last_frame; the error says what is wrong with `text`.
core::Status ParseFrames(const std::string& text, import::ImportOptions* o) {
  if (text.empty()) return core::Status::Ok();
  const size_t colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    size_t used = 0;
    const std::string first = text.substr(0, colon), last = text.substr(colon + 1);
    o->first_frame = std::stoi(first, &used);
    if (used != first.size()) throw std::invalid_argument("not a number");
    o->last_frame = 0;
    if (!last.empty()) o->last_frame = std::stoi(last, &used);
    if (!last.empty() && used != last.size()) throw std::invalid_argument("not a number");
  } catch (const std::exception&) {
    return core::InvalidArgument("must be FIRST:LAST, e.g. 1:300; got '" + text + "'");
  }
  if (o->first_frame < 1 || (o->last_frame != 0 && o->last_frame < o->first_frame)) {
    return core::InvalidArgument("needs 1 <= FIRST <= LAST; got '" + text + "'");
  }
  return core::Status::Ok();
}

// Checks --frames while the command line is parsed, so that a bad range is a usage error:
// "--frames: must be FIRST:LAST, e.g. 1:300; got 'bad'".
CLI::Validator FrameRange() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        import::ImportOptions scratch;
        core::Status parsed = ParseFrames(text, &scratch);
        return parsed.ok() ? "" : parsed.message();
      },
      "FIRST:LAST", "FrameRange");
}

void AddCommonOptions(CLI::App* cmd, ImportArgs* a) {
  import::ImportOptions& o = a->options;
  cmd->add_option("--out", a->out, "bundle directory to write (new or empty)")->required();
  cmd->add_option("--name", o.name, "session name (default: the source's name)");
  cmd->add_option("--labels", o.labels_csv, "CSV of start,end,label time ranges (seconds)");
  cmd->add_option("--frames", a->frames, "FIRST:LAST source frames to use, 1-based inclusive")
      ->check(FrameRange());
  cmd->add_option("--keyframe-distance", o.keyframes.distance, "metres travelled between keyframes")
      ->capture_default_str();
  cmd->add_option("--keyframe-rotation", o.keyframes.rotation_deg,
                  "degrees turned between keyframes")
      ->capture_default_str();
  cmd->add_option("--keyframe-interval", o.keyframes.interval,
                  "seconds between keyframes when standing still")
      ->capture_default_str();
  cmd->add_option("--voxel", o.cloud.voxel_size, "cloud voxel size in metres")
      ->capture_default_str();
  cmd->add_option("--max-depth", o.cloud.max_depth, "farthest depth kept in metres")
      ->capture_default_str();
  cmd->add_flag("--align-gravity", o.gravity.align,
                "rotate the session frame so that gravity is -z");
  cmd->add_option("--max-tilt", o.gravity.max_tilt_deg,
                  "degrees of tilt accepted without --align-gravity")
      ->capture_default_str();
}

// Runs one import; --frames was checked when parsed (FrameRange). Each keyframe is written
// into OUT.partial as soon as it is built (BundleWriter), so memory does not grow with the
// keyframes; OUT appears, whole, only when the import succeeds.
int Run(ImportArgs& a, const std::function<core::StatusOr<core::Session>()>& import) {
  core::Status frames = ParseFrames(a.frames, &a.options);
  if (!frames.ok()) return UsageError("--frames: " + frames.message());
  auto writer = BundleWriter::Create(a.out);
  if (!writer.ok()) return Fail(writer.status());
  BundleWriter& bundle = **writer;
  a.options.keyframe_sink = [&bundle](const core::Keyframe& k) { return bundle.AddKeyframe(k); };
  const bool tty = isatty(fileno(stderr));
  a.options.log = [](const std::string& line) { std::cerr << line << "\n"; };
  int last_shown = -1;
  if (tty) {
    a.options.progress = [&last_shown](int done, int total) {
      if (done == last_shown || (done % 10 != 0 && done != total)) return;
      last_shown = done;
      std::cerr << "\rreading frame " << done << "/" << total << std::flush;
      if (done == total) std::cerr << "\n";
    };
  }
  auto session = import();
  if (!session.ok()) return Fail(session.status());  // the writer removes OUT.partial
  core::Status written = bundle.Finish(session->header);
  if (!written.ok()) return Fail(written);
  auto check = ReadBundleHeader(a.out);
  if (!check.ok()) return Fail(check.status());
  std::cout << "wrote " << a.out << ": session " << session->header.id << ", "
            << session->header.vertices.size() << " keyframes, "
            << session->header.edges.size() << " odometry edges\n";
  return 0;
}

}  // namespace

void AddBundleImportCommand(CLI::App& bundle_command, std::function<int()>* action) {
  auto args = std::make_shared<ImportArgs>();
  auto* cmd = bundle_command.add_subcommand(
      "import", "Write a session bundle from a real recording (docs/recordings.md)");
  cmd->require_subcommand(1);

  auto* bag = cmd->add_subcommand("rosbag2", "A ROS 2 bag: MCAP or SQLite3 (.db3)");
  bag->add_option("BAG", args->source, "bag folder, .mcap or .db3 file")->required();
  import::Rosbag2Options& t = args->rosbag2;
  bag->add_option("--color-topic", t.color_topic, "sensor_msgs/Image colour or grey");
  bag->add_option("--depth-topic", t.depth_topic, "sensor_msgs/Image depth (16UC1 or 32FC1)");
  bag->add_option("--right-topic", t.right_topic, "sensor_msgs/Image right stereo image");
  bag->add_option("--camera-info-topic", t.camera_info_topic, "sensor_msgs/CameraInfo");
  bag->add_option("--right-camera-info-topic", t.right_camera_info_topic,
                  "sensor_msgs/CameraInfo of the right camera");
  bag->add_option("--odom-topic", t.odom_topic, "nav_msgs/Odometry of the base");
  bag->add_option("--odom-frame", t.odom_frame, "with --base-frame: poses from /tf");
  bag->add_option("--base-frame", t.base_frame, "the base frame in /tf");
  bag->add_option("--imu-topic", t.imu_topic, "sensor_msgs/Imu for the gravity check");
  bag->add_option("--sync-tolerance", t.sync_tolerance,
                  "seconds between a colour image and its depth or right image")
      ->capture_default_str();
  AddCommonOptions(bag, args.get());
  bag->callback([args, action] {
    *action = [args] {
      return Run(*args,
                 [&] { return import::ImportRosbag2(args->source, args->rosbag2, args->options); });
    };
  });

  auto* tum = cmd->add_subcommand("tum-rgbd", "A TUM RGB-D dataset folder");
  tum->add_option("DIR", args->source, "folder with rgb.txt and depth.txt")->required();
  tum->add_option("--trajectory", args->tum.trajectory, "TUM trajectory of the colour camera")
      ->required();
  tum->add_option("--fx", args->tum.fx)->capture_default_str();
  tum->add_option("--fy", args->tum.fy)->capture_default_str();
  tum->add_option("--cx", args->tum.cx)->capture_default_str();
  tum->add_option("--cy", args->tum.cy)->capture_default_str();
  tum->add_option("--depth-scale", args->tum.depth_scale, "depth units per metre")
      ->capture_default_str();
  AddCommonOptions(tum, args.get());
  tum->callback([args, action] {
    *action = [args] {
      return Run(*args,
                 [&] { return import::ImportTumRgbd(args->source, args->tum, args->options); });
    };
  });

  auto* euroc = cmd->add_subcommand("euroc", "A EuRoC ASL folder (stereo: depth from SGBM)");
  euroc->add_option("DIR", args->source, "folder with mav0/cam0 and mav0/cam1")->required();
  euroc->add_option("--trajectory", args->euroc.trajectory, "TUM trajectory of the body frame")
      ->required();
  AddCommonOptions(euroc, args.get());
  euroc->callback([args, action] {
    *action = [args] {
      return Run(*args,
                 [&] { return import::ImportEuroc(args->source, args->euroc, args->options); });
    };
  });

  auto* frames = cmd->add_subcommand("frames", "Any SLAM's keyframes: trajectory + images");
  import::FramesOptions& f = args->frames_source;
  frames->add_option("--images", f.images, "folder of colour images")->required();
  frames->add_option("--depth", f.depth, "folder of 16-bit depth images");
  frames->add_option("--trajectory", f.trajectory, "TUM trajectory (e.g. KeyFrameTrajectory.txt)")
      ->required();
  frames->add_option("--camera", f.camera_yaml, "a bundle's session.yaml with the camera")
      ->required();
  frames->add_flag("--trajectory-of-base", f.trajectory_of_base,
                   "the trajectory is of the base frame, not of the camera");
  AddCommonOptions(frames, args.get());
  frames->callback([args, action] {
    *action = [args] {
      return Run(*args, [&] { return import::ImportFrames(args->frames_source, args->options); });
    };
  });
}

}  // namespace exomap::client
