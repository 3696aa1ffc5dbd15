#pragma once
// SDF importer: a Gazebo SDF world (or model) built of boxes becomes a World. Poses of
// nested models, includes, links and collisions compose (each <pose> is relative to its
// parent). Boxes of links or models whose name contains `wall_name_pattern` become walls,
// other boxes and upright cylinders become objects; meshes, planes and spheres are skipped
// and listed in the result's diagnostics.

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "sim/world.h"

namespace exomap::sim {

// How to read the SDF and what to make of it.
struct SdfImportOptions {
  // Folders searched for model://NAME (as NAME/model.sdf); empty = "<file dir>/../models"
  // and "<file dir>".
  std::vector<std::filesystem::path> model_paths;
  std::string wall_name_pattern = "wall";  // case-insensitive substring of link/model name
  bool use_visuals = false;  // true: read <visual> geometry too (collisions only by default)
  double floor_z = 0.0;
  double ceiling_z = 2.5;              // floor and ceiling room over the walls' bounds
  double max_tilt_deg = 1.0;           // boxes tilted more than this become bounding boxes
  std::filesystem::path labels;        // optional place-labels YAML; empty = none
  std::string name;                    // world name; empty = the SDF world/model name
};

// The imported world and what the import did.
struct SdfImportResult {
  World world;
  int walls = 0;
  int objects = 0;
  int tilted = 0;                     // boxes replaced by their upright bounding box
  std::vector<std::string> skipped;   // "model/link/collision: mesh" etc.
};

// One box of the SDF with its pose composed into the world frame.
struct SdfBox {
  std::string name;   // "model/link/collision"
  bool is_wall = false;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // box centre in the world
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  bool cylinder = false;  // then size = (2 r, 2 r, length)
};

// Parses an SDF pose "x y z roll pitch yaw" (radians; fixed-axis roll-pitch-yaw, as SDF).
core::StatusOr<Eigen::Isometry3d> ParseSdfPose(const std::string& text);

// Reads the SDF file's boxes and cylinders in the world frame (no World conversion).
core::StatusOr<std::vector<SdfBox>> ReadSdfBoxes(const std::filesystem::path& path,
                                                 const SdfImportOptions& options,
                                                 std::vector<std::string>* skipped);

// Reads an SDF file and converts it into a World.
core::StatusOr<SdfImportResult> ImportSdfWorld(const std::filesystem::path& path,
                                               const SdfImportOptions& options);

}  // namespace exomap::sim
