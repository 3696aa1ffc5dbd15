#pragma once
// Place labels on the map for navigation: which place a goal label names, and which
// places a path passes through.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "server/map_view.h"

namespace exomap::server {

// The place labelled `label` whose centroid is nearest `from` (x-y), or null when no place
// has that label.
const LabelledPlace* NearestPlaceWithLabel(const std::vector<LabelledPlace>& places,
                                           const std::string& label, const Eigen::Vector2d& from);

// The distinct non-empty labels of `places`, sorted.
std::vector<std::string> KnownLabels(const std::vector<LabelledPlace>& places);

// The labels of the places a polyline passes through, in order, consecutive repeats
// collapsed: the polyline is sampled every `step` metres and each sample takes the label of
// the nearest place vertex within `max_distance` (x-y); samples with none are skipped.
std::vector<std::string> PlacesAlongPath(const std::vector<LabelledPlace>& places,
                                         const std::vector<Eigen::Vector2d>& path,
                                         double max_distance = 1.5, double step = 0.25);

}  // namespace exomap::server
