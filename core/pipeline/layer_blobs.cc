// A version's layers as version blobs, and back (MapStore names them).

#include <string_view>

#include "core/change/change_detection.h"
#include "core/common/blob_header.h"
#include "core/pipeline/layer_parts.h"
#include "core/pipeline/map_layers.h"
#include "core/recognition/byte_io.h"
#include "core/terrain/elevation_serialization.h"

namespace exomap::core::pipeline {
namespace {

using recognition::ByteReader;
using recognition::ByteWriter;

// Version 2: a blob header ("EXSS"), then the digest, the count and each id's length and
// bytes. Version 1 (earlier releases, no magic): the same body and a CRC-32 trailer.
constexpr BlobFormat kSettledSessionsFormat{"settled sessions blob", "EXSS", 2};

std::string SerializeSettledSessions(const SettledSessions& settled) {
  std::string bytes;
  ByteWriter out(&bytes);
  out.Put(settled.pose_digest);
  out.Put(static_cast<uint64_t>(settled.ids.size()));
  for (const std::string& id : settled.ids) {
    out.Put(static_cast<uint32_t>(id.size()));
    out.PutBytes(id.data(), id.size());
  }
  return WrapBlob(kSettledSessionsFormat, bytes);
}

StatusOr<SettledSessions> DeserializeSettledSessions(std::string_view bytes) {
  std::string_view payload;
  if (bytes.substr(0, 4) == kSettledSessionsFormat.magic) {
    StatusOr<std::string_view> unwrapped = UnwrapBlob(kSettledSessionsFormat, bytes);
    if (!unwrapped.ok()) return unwrapped.status();
    payload = *unwrapped;
  } else if (!recognition::CheckCrcTrailer(bytes, &payload)) {
    return DataLoss("the settled sessions blob fails its CRC check (version 1)");
  }
  ByteReader in(payload);
  SettledSessions settled;
  uint64_t count = 0;
  if (!in.Get(&settled.pose_digest) || !in.Get(&count) || count > in.remaining() / 4) {
    return DataLoss("the settled sessions blob is cut short");
  }
  for (uint64_t i = 0; i < count; ++i) {
    uint32_t size = 0;
    if (!in.Get(&size) || size > in.remaining())
      return DataLoss("a settled session id is cut short");
    std::string& id = settled.ids.emplace_back(size, '\0');
    in.GetBytes(id.data(), size);
  }
  return settled;
}

StatusOr<std::shared_ptr<const octomap::OcTree>> LoadTreeBlob(MapStore& maps, int64_t version,
                                                              const char* name) {
  StatusOr<std::string> bytes = maps.GetVersionBlob(version, name);
  if (bytes.status().code() == StatusCode::kNotFound) {
    return std::shared_ptr<const octomap::OcTree>();
  }
  if (!bytes.ok()) return bytes.status();
  StatusOr<std::unique_ptr<octomap::OcTree>> tree = change::DeserializeOctree(*bytes);
  if (!tree.ok()) {
    return DataLoss("map version " + std::to_string(version) + " blob " + name + ": " +
                    tree.status().message());
  }
  return std::shared_ptr<const octomap::OcTree>(std::move(tree).value());
}

Status LoadSettled(MapStore& maps, int64_t version, MapLayers& layers) {
  auto settled = LoadTreeBlob(maps, version, kSettledOctreeBlob);
  if (!settled.ok()) return settled.status();
  StatusOr<std::string> ids = maps.GetVersionBlob(version, kSettledSessionsBlob);
  if (ids.status().code() == StatusCode::kNotFound) return Status::Ok();  // an older version
  if (!ids.ok()) return ids.status();
  StatusOr<SettledSessions> parsed = DeserializeSettledSessions(*ids);
  if (!parsed.ok()) {
    return DataLoss("map version " + std::to_string(version) + ": " + parsed.status().message());
  }
  layers.settled = *settled;
  layers.settled_sessions = std::move(parsed).value();
  return Status::Ok();
}

Status LoadElevation(MapStore& maps, int64_t version, MapLayers& layers) {
  StatusOr<std::string> bytes = maps.GetVersionBlob(version, kElevationBlob);
  if (bytes.status().code() == StatusCode::kNotFound) return Status::Ok();
  if (!bytes.ok()) return bytes.status();
  StatusOr<terrain::ElevationMap> elevation = terrain::DeserializeElevationMap(*bytes);
  if (!elevation.ok()) return elevation.status();
  layers.elevation = std::make_shared<terrain::ElevationMap>(std::move(elevation).value());
  return Status::Ok();
}

Status LoadRoadmap(MapStore& maps, const MapState& state, const MapLayerOptions& options,
                   MapLayers& layers) {
  StatusOr<std::string> bytes = maps.GetVersionBlob(state.version, kRoadmapBlob);
  if (bytes.status().code() == StatusCode::kNotFound) return Status::Ok();
  if (!bytes.ok()) return bytes.status();
  if (!layers.elevation || !layers.lifelong) return Status::Ok();
  planning::NavigationGrid nav =
      NavigationFor(*layers.elevation, *layers.lifelong, state, options.planner);
  auto roadmap = planning::Roadmap::Deserialize(*bytes, std::move(nav), layers.elevation.get(),
                                                options.planner);
  if (!roadmap.ok()) return roadmap.status();
  layers.roadmap = std::shared_ptr<const planning::Roadmap>(std::move(roadmap).value());
  return Status::Ok();
}

}  // namespace

std::map<std::string, std::string> LayerBlobs(const MapLayers& layers) {
  std::map<std::string, std::string> blobs;
  if (layers.lifelong) blobs[kLifelongOctreeBlob] = change::SerializeOctree(*layers.lifelong);
  if (layers.removed) blobs[kRemovedOctreeBlob] = change::SerializeOctree(*layers.removed);
  if (layers.added) blobs[kAddedOctreeBlob] = change::SerializeOctree(*layers.added);
  if (layers.elevation) blobs[kElevationBlob] = terrain::SerializeElevationMap(*layers.elevation);
  if (layers.roadmap) blobs[kRoadmapBlob] = layers.roadmap->Serialize();
  if (layers.settled) blobs[kSettledOctreeBlob] = change::SerializeOctree(*layers.settled);
  if (layers.lifelong)
    blobs[kSettledSessionsBlob] = SerializeSettledSessions(layers.settled_sessions);
  return blobs;
}

StatusOr<std::shared_ptr<const octomap::OcTree>> LoadSettledOctree(MapStore& maps,
                                                                   int64_t version) {
  return LoadTreeBlob(maps, version, kSettledOctreeBlob);
}

StatusOr<MapLayers> LoadLayers(MapStore& maps, SessionStore& store, const MapState& state,
                               const MapLayerOptions& options) {
  MapLayers layers;
  layers.version = state.version;
  if (state.version == 0) return layers;
  auto lifelong = LoadTreeBlob(maps, state.version, kLifelongOctreeBlob);
  if (!lifelong.ok()) return lifelong.status();
  layers.lifelong = *lifelong;
  auto removed = LoadTreeBlob(maps, state.version, kRemovedOctreeBlob);
  if (!removed.ok()) return removed.status();
  layers.removed = *removed;
  auto added = LoadTreeBlob(maps, state.version, kAddedOctreeBlob);
  if (!added.ok()) return added.status();
  layers.added = *added;
  EXOMAP_RETURN_IF_ERROR(LoadSettled(maps, state.version, layers));
  EXOMAP_RETURN_IF_ERROR(LoadElevation(maps, state.version, layers));
  EXOMAP_RETURN_IF_ERROR(LoadRoadmap(maps, state, options, layers));

  auto clusters = ClustersOf(store, state, options.terrain);
  if (!clusters.ok()) return clusters.status();
  layers.places = PlacesOf(*clusters, state);
  return layers;
}

}  // namespace exomap::core::pipeline
