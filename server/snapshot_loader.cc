#include "server/snapshot_loader.h"

namespace exomap::server {

core::StatusOr<std::shared_ptr<const MapSnapshot>> LoadSnapshot(core::MapStore& maps,
                                                                core::SessionStore& store,
                                                                const core::MapState& state) {
  auto layers = core::pipeline::LoadLayers(maps, store, state, core::pipeline::MapLayerOptions());
  if (!layers.ok()) return layers.status();
  return MakeSnapshot(state, *layers);
}

std::shared_ptr<const MapSnapshot> MakeSnapshot(
    const core::MapState& state, const core::pipeline::MapLayers& layers,
    std::shared_ptr<const core::localization::LocalizationIndex> localization) {
  auto snapshot = std::make_shared<MapSnapshot>();
  snapshot->version = state.version;
  snapshot->state = state;
  snapshot->lifelong = layers.lifelong;
  snapshot->elevation = layers.elevation;
  snapshot->roadmap = layers.roadmap;
  snapshot->places = layers.places;
  snapshot->localization = std::move(localization);
  return snapshot;
}

}  // namespace exomap::server
