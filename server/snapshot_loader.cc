#include "server/snapshot_loader.h"

#include "server/map_layers.h"

namespace exomap::server {

core::StatusOr<std::shared_ptr<const MapSnapshot>> LoadSnapshot(core::MapStore& maps,
                                                                core::SessionStore& store,
                                                                const core::MapState& state) {
  core::StatusOr<MapLayers> layers = LoadLayers(maps, store, state, MapLayerOptions());
  if (!layers.ok()) return layers.status();
  return MakeSnapshot(state, *layers);
}

}  // namespace exomap::server
