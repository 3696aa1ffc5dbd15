#pragma once
// The ROS 2 bags that tests/import/fixtures/make_bags.mjs writes from the real EuRoC data
// (with the Foxglove npm libraries), generated once per test binary into a temp folder.

#include <filesystem>
#include <string>

#include "tests/missing_data.h"

namespace exomap::import::testing {

// The real-data folder (EXOMAP_DATA_DIR).
using exomap::testing::RealData;

// Returns the folder holding the generated bags, or "" with *why set when they cannot be
// made (no real data, no node, no node_modules: run `npm ci --prefix tests/import/fixtures`).
std::filesystem::path FixtureBags(std::string* why);

// A fresh, empty folder `name` under this process's scratch folder, which is removed (with
// the generated bags) when the test binary exits.
std::filesystem::path ScratchDir(const std::string& name);

}  // namespace exomap::import::testing
