#pragma once
// Pieces of the bundle reader and writer (docs/formats.md); not a public API.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <unordered_set>
#include <vector>

#include "core/common/status.h"
#include "core/session/session.h"

namespace exomap::client::internal {

// The value of session.yaml's `format` key this code reads and writes.
inline constexpr char kBundleFormat[] = "exomap-bundle/1";
// Largest file the reader loads into memory.
inline constexpr int64_t kMaxFileBytes = int64_t{512} << 20;

// Returns the bytes of dir/rel; errors name `rel` ("keyframes/3/depth.png: missing").
// Refuses symbolic links as RefuseSymlinks does.
core::StatusOr<std::string> ReadBundleFile(const std::filesystem::path& dir,
                                           const std::string& rel);

// Ok unless dir/rel, or a folder between dir and it, is a symbolic link: a bundle holds its
// files itself, so reading one never leaves the bundle. The error names the link in the
// bundle and where it points ("keyframes/etc: is a symbolic link (to ../../etc); ...").
core::Status RefuseSymlinks(const std::filesystem::path& dir, const std::string& rel);

// True when dir/rel is there, a symbolic link (even one pointing nowhere) included.
bool BundleEntryExists(const std::filesystem::path& dir, const std::string& rel);

// Writes bytes to dir/rel, replacing any file there.
core::Status WriteBundleFile(const std::filesystem::path& dir, const std::string& rel,
                             const std::string& bytes);

// Formats Unix milliseconds as ISO 8601 UTC: 2026-12-12T10:00:00Z (".123" when ms != 0).
std::string FormatUtc(int64_t unix_ms);

// Parses YYYY-MM-DDTHH:MM:SS[.fff]Z into Unix milliseconds; false when malformed.
bool ParseUtc(const std::string& text, int64_t* unix_ms);

// Parses session.yaml into the header's id, name, device, started_at_ms and camera.
core::Status ParseSessionYaml(const std::string& text, core::SessionHeader* header);

// Returns session.yaml for a header (deterministic, doubles with %.17g).
std::string EncodeSessionYaml(const core::SessionHeader& header);

// Parses labels.csv; returns vertex id -> label for the rows present.
core::StatusOr<std::map<int64_t, std::string>> ParseLabelsCsv(
    const std::string& text, const std::unordered_set<int64_t>& vertex_ids);

// Parses vertex_times.csv; returns vertex id -> timestamp (seconds) for the rows present.
core::StatusOr<std::map<int64_t, double>> ParseVertexTimesCsv(
    const std::string& text, const std::unordered_set<int64_t>& vertex_ids);

// Returns labels.csv: the header line and one row per vertex, in vertex order.
std::string EncodeLabelsCsv(const std::vector<core::Vertex>& vertices);

// Returns vertex_times.csv: the header line and one row per vertex, in vertex order.
std::string EncodeVertexTimesCsv(const std::vector<core::Vertex>& vertices);

// Formats a double so that it reads back exactly (%.17g).
std::string FormatDouble(double value);

}  // namespace exomap::client::internal
