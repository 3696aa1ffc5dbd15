#pragma once
// Choosing a ROS 2 bag's topics for the importer: given by flags (checked against the bag),
// else by message type and name.

#include <string>
#include <vector>

#include "core/common/status.h"
#include "import/bag_reader.h"
#include "import/importers.h"

namespace exomap::import {

// Fills every empty topic of `topics` that the bag can supply and reports each choice
// through `log`. Errors: a named topic that is missing or of another type; no colour image;
// neither depth nor a right image; no odometry topic and no --odom-frame/--base-frame.
core::Status PickTopics(const BagReader& bag, Rosbag2Options* topics,
                        const std::function<void(const std::string&)>& log);

}  // namespace exomap::import
