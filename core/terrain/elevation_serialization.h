#pragma once
// Compact binary form of an ElevationMap, stored once per map version.
// Layout (little-endian): the blob header (core/common/blob_header.h: "EXEL", version 2,
// size, CRC-32), then float64 origin x, y, resolution, int32 width, height, then per layer
// (elevation, traversability) runs of (uint32 unknown count, uint32 known count, known count x
// float32). Version 1 (earlier releases) is still read.

#include <string>
#include <string_view>

#include "core/common/status.h"
#include "core/terrain/elevation_map.h"

namespace exomap::core::terrain {

// Returns the bytes of `map` (unknown cells cost nothing beyond their run lengths).
std::string SerializeElevationMap(const ElevationMap& map);

// Parses SerializeElevationMap's bytes, or version 1's; kDataLoss when they are truncated,
// corrupt, or their magic or version is not ours.
core::StatusOr<ElevationMap> DeserializeElevationMap(std::string_view bytes);

}  // namespace exomap::core::terrain
