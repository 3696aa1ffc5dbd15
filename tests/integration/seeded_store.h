#pragma once
// A store written directly (no daemon) as exomapd would leave it after merging synthetic
// sessions one per version: features, vocabulary and BoW vectors stored, each version's
// poses the uploaded ones, and octree blobs built from the keyframe clouds. Lets the
// version tests run without depending on the merge pipeline accepting synthetic walks.

#include <filesystem>
#include <string>
#include <vector>

namespace exomap::testing {

// Stores synthetic sessions with the given seeds and commits version i (1-based) holding
// the first i of them, with lifelong/removed/added octree blobs when `with_octrees`.
// Returns the session ids in merge order; empty (and a gtest failure) on error.
std::vector<std::string> SeedStore(const std::filesystem::path& store,
                                   const std::vector<int>& seeds, bool with_octrees = true);

}  // namespace exomap::testing
