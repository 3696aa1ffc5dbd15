// Roadmap::Serialize / Deserialize: a blob header ("EXRM", format 2, CRC-32) and the grid
// geometry and footprint the roadmap was built for, milestones (x, y, yaw as float64), edges
// (uint32 pairs); little-endian. Format 1 (earlier releases) had the same body after "EXRM"
// and the format number, with no size and no CRC; it is still read.

#include <cstring>

#include "core/common/blob_header.h"
#include "core/common/stopwatch.h"
#include "core/planning/prm_builder.h"
#include "core/planning/roadmap.h"

namespace exomap::core::planning {
namespace {

constexpr BlobFormat kRoadmapBlob{"roadmap", "EXRM", 2};
constexpr uint32_t kHeaderlessFormat = 1;  // magic and format number, then the body

template <typename T>
void Put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  bool Get(T* value) {
    if (bytes_.size() - pos_ < sizeof(T)) return false;
    std::memcpy(value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  size_t pos_ = 0;
};

}  // namespace

std::string Roadmap::Serialize() const {
  std::string out;
  const terrain::GridGeometry& g = grid_.grid;
  Put(out, g.origin.x());
  Put(out, g.origin.y());
  Put(out, g.resolution);
  Put(out, static_cast<int32_t>(g.width));
  Put(out, static_cast<int32_t>(g.height));
  Put(out, options_.footprint_x);
  Put(out, options_.footprint_y);
  Put(out, static_cast<uint64_t>(graph_.milestones.size()));
  for (const Milestone& m : graph_.milestones) {
    Put(out, m.x);
    Put(out, m.y);
    Put(out, m.yaw);
  }
  const auto edges = EdgeList(graph_);
  Put(out, static_cast<uint64_t>(edges.size()));
  for (const auto& [u, v] : edges) {
    Put(out, static_cast<uint32_t>(u));
    Put(out, static_cast<uint32_t>(v));
  }
  return WrapBlob(kRoadmapBlob, out);
}

StatusOr<std::unique_ptr<Roadmap>> Roadmap::Deserialize(std::string_view bytes,
                                                        NavigationGrid grid,
                                                        const terrain::ElevationMap* elevation,
                                                        const PlannerOptions& options) {
  const Stopwatch watch;
  StatusOr<std::string_view> body =
      BlobBody(kRoadmapBlob, bytes, kHeaderlessFormat, HeaderlessLayout::kNoChecksum);
  if (!body.ok()) return body.status();
  Reader in(*body);
  terrain::GridGeometry g;
  int32_t width = 0, height = 0;
  double footprint_x = 0, footprint_y = 0;
  uint64_t count = 0;
  if (!in.Get(&g.origin.x()) || !in.Get(&g.origin.y()) || !in.Get(&g.resolution) ||
      !in.Get(&width) || !in.Get(&height) || !in.Get(&footprint_x) || !in.Get(&footprint_y) ||
      !in.Get(&count)) {
    return DataLoss("roadmap header truncated");
  }
  g.width = width;
  g.height = height;
  if (!(g == grid.grid)) return InvalidArgument("the roadmap was built on another grid geometry");
  if (footprint_x != options.footprint_x || footprint_y != options.footprint_y) {
    return InvalidArgument("the roadmap was built for another footprint");
  }
  if (count > in.remaining() / 24) return DataLoss("roadmap milestones truncated");
  std::vector<Milestone> milestones(count);
  for (Milestone& m : milestones) {
    in.Get(&m.x);
    in.Get(&m.y);
    in.Get(&m.yaw);
  }
  uint64_t edge_count = 0;
  if (!in.Get(&edge_count) || edge_count > in.remaining() / 8) {
    return DataLoss("roadmap edges truncated");
  }
  std::vector<std::pair<int32_t, int32_t>> edges(edge_count);
  for (auto& [u, v] : edges) {
    uint32_t a = 0, b = 0;
    in.Get(&a);
    in.Get(&b);
    if (a >= count || b >= count) return DataLoss("roadmap edge names a missing milestone");
    u = static_cast<int32_t>(a);
    v = static_cast<int32_t>(b);
  }
  if (in.remaining() != 0) return DataLoss("trailing bytes after the roadmap");
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgument("planner options: " + why);
  if (elevation != nullptr && !(elevation->grid == grid.grid)) {
    return InvalidArgument("the elevation map's geometry differs from the navigation grid's");
  }
  std::unique_ptr<Roadmap> roadmap(new Roadmap(std::move(grid), elevation, options));
  roadmap->FinishGraph(std::move(milestones), std::move(edges));
  roadmap->stats_ = {static_cast<int64_t>(roadmap->graph_.milestones.size()),
                     roadmap->graph_.edge_count(), roadmap->graph_.component_count,
                     watch.Seconds()};
  return roadmap;
}

}  // namespace exomap::core::planning
