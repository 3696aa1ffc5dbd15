#include "core/terrain/elevation_serialization.h"

#include <cmath>

#include "core/common/blob_header.h"
#include "core/recognition/byte_io.h"

namespace exomap::core::terrain {
namespace {

using recognition::ByteReader;
using recognition::ByteWriter;

// Version 2: a blob header, then the body. Version 1 (earlier releases): "EXEL", version 1,
// the same body and a CRC-32 trailer over all of it; still read.
constexpr BlobFormat kElevationBlob{"elevation map", "EXEL", 2};
constexpr uint32_t kTrailerVersion = 1;
constexpr int64_t kMaxCells = int64_t{1} << 31;

// Appends a layer as runs of (unknown count, known count, known values).
void PutLayer(const std::vector<float>& layer, ByteWriter& out) {
  size_t i = 0;
  while (i < layer.size()) {
    size_t unknown = 0, known = 0;
    while (i + unknown < layer.size() && std::isnan(layer[i + unknown])) ++unknown;
    const size_t first_known = i + unknown;
    while (first_known + known < layer.size() && !std::isnan(layer[first_known + known])) ++known;
    out.Put(static_cast<uint32_t>(unknown));
    out.Put(static_cast<uint32_t>(known));
    if (known > 0) out.PutBytes(&layer[first_known], known * sizeof(float));
    i = first_known + known;
  }
}

// Reads a layer of `cells` values written by PutLayer; false when the runs do not add up.
bool GetLayer(ByteReader& in, int64_t cells, std::vector<float>* layer) {
  layer->assign(cells, kUnknown);
  int64_t i = 0;
  while (i < cells) {
    uint32_t unknown = 0, known = 0;
    if (!in.Get(&unknown) || !in.Get(&known)) return false;
    if (unknown + static_cast<int64_t>(known) == 0 || i + unknown + known > cells) return false;
    i += unknown;
    if (!in.GetBytes(&(*layer)[i], known * sizeof(float))) return false;
    i += known;
  }
  return true;
}

}  // namespace

std::string SerializeElevationMap(const ElevationMap& map) {
  std::string bytes;
  ByteWriter out(&bytes);
  out.Put(map.grid.origin.x());
  out.Put(map.grid.origin.y());
  out.Put(map.grid.resolution);
  out.Put(static_cast<int32_t>(map.grid.width));
  out.Put(static_cast<int32_t>(map.grid.height));
  PutLayer(map.elevation, out);
  PutLayer(map.traversability, out);
  return WrapBlob(kElevationBlob, bytes);
}


core::StatusOr<ElevationMap> DeserializeElevationMap(std::string_view bytes) {
  core::StatusOr<std::string_view> body =
      BlobBody(kElevationBlob, bytes, kTrailerVersion, HeaderlessLayout::kCrc32Trailer);
  if (!body.ok()) return body.status();
  ByteReader in(*body);
  ElevationMap map;
  int32_t width = 0, height = 0;
  if (!in.Get(&map.grid.origin.x()) || !in.Get(&map.grid.origin.y()) ||
      !in.Get(&map.grid.resolution) || !in.Get(&width) || !in.Get(&height))
    return core::DataLoss("elevation map header is truncated");
  if (width < 0 || height < 0 || static_cast<int64_t>(width) * height > kMaxCells ||
      !(map.grid.resolution > 0))
    return core::DataLoss("elevation map header has an impossible size or resolution");
  map.grid.width = width;
  map.grid.height = height;
  if (!GetLayer(in, map.grid.cell_count(), &map.elevation) ||
      !GetLayer(in, map.grid.cell_count(), &map.traversability) || in.remaining() != 0)
    return core::DataLoss("elevation map layers are truncated or inconsistent");
  return map;
}

}  // namespace exomap::core::terrain
