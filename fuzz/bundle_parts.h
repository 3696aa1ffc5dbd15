#pragma once
// How fuzz_bundle's input holds a whole bundle: parts "NAME\nBYTES" joined by kPartSeparator,
// NAME a file of a bundle (session.yaml, graph.g2o, labels.csv, vertex_times.csv or
// keyframes/<digits>/{color.png,depth.png,right.png,cloud.ply}). fuzz_seeds packs real bundles
// so; the fuzzer unpacks its input into a folder and reads it with client::ReadBundle.

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace exomap::fuzz {

inline constexpr std::string_view kPartSeparator = "\n--exomap-fuzz-part--\n";

// The parts of `input` whose name is a bundle file; other parts are dropped.
std::vector<std::pair<std::string, std::string>> SplitBundleParts(std::string_view input);

// Joins (name, bytes) parts into one input.
std::string JoinBundleParts(const std::vector<std::pair<std::string, std::string>>& parts);

// Packs every regular file under `dir` (a bundle) with its path relative to `dir`.
std::string PackBundleDir(const std::filesystem::path& dir);

}  // namespace exomap::fuzz
