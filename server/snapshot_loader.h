#pragma once
// Builds the snapshot queries use from a committed map version's stored blobs (daemon
// start, rollback). The merge job builds its snapshots itself from what it just computed.

#include <memory>

#include "core/pipeline/map_layers.h"
#include "core/store/map_store.h"
#include "core/store/session_store.h"
#include "server/map_view.h"

namespace exomap::server {

// Loads map version `state.version` (state as MapStore::LoadVersion/LoadHead returns it):
// its lifelong octree, elevation map and roadmap blobs (absent blobs leave null pointers)
// and the place clusters from the sessions' labels. Version 0 gives an empty snapshot.
core::StatusOr<std::shared_ptr<const MapSnapshot>> LoadSnapshot(core::MapStore& maps,
                                                                core::SessionStore& store,
                                                                const core::MapState& state);

// The snapshot queries use for `state` with its `layers` (and, for the head, the index
// Localize searches; older versions have none).
std::shared_ptr<const MapSnapshot> MakeSnapshot(
    const core::MapState& state, const core::pipeline::MapLayers& layers,
    std::shared_ptr<const core::localization::LocalizationIndex> localization = nullptr);

}  // namespace exomap::server
