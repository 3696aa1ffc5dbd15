// Session octrees from placed scans, serialisation and voxel export.

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <sstream>

#include "core/change/change_detection.h"
#include "core/change/octree_voxels.h"
#include "core/common/parallel.h"

namespace exomap::core::change {

bool OctreeOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* message) {
    if (why) *why = message;
    return false;
  };
  if (!(resolution > 0)) return fail("resolution must be positive");
  if (!(max_range > 0)) return fail("max_range must be positive");
  if (!(prob_hit > 0.5 && prob_hit < 1)) return fail("prob_hit must be in (0.5, 1)");
  if (!(prob_miss > 0 && prob_miss < 0.5)) return fail("prob_miss must be in (0, 0.5)");
  if (!(clamping_min > 0 && clamping_min < 0.5 && clamping_max > 0.5 && clamping_max < 1))
    return fail("clamping thresholds must be in (0, 0.5) and (0.5, 1)");
  return true;
}

PlacedScan PlaceKeyframeScan(const Pose& T_map_base, const Pose& T_base_camera,
                             const std::vector<Eigen::Vector3f>& cloud_in_base) {
  const Eigen::Isometry3d map_base = T_map_base.ToIsometry();
  const Eigen::Isometry3f map_base_f = map_base.cast<float>();
  PlacedScan scan;
  scan.origin = (map_base * T_base_camera.ToIsometry()).translation();
  scan.points.reserve(cloud_in_base.size());
  for (const auto& p : cloud_in_base) {
    if (p.allFinite()) scan.points.push_back(map_base_f * p);
  }
  return scan;
}

namespace {

// The voxels one scan's rays mark free and occupied, as insertPointCloud with discretize
// computes them before updating the tree.
struct ScanUpdate {
  octomap::KeySet free, occupied;
};

// Computes one scan's update on a scratch tree of the same resolution (OctoMap's ray
// tracing keeps a per-tree buffer, so concurrent scans each need their own tree).
ScanUpdate ComputeScanUpdate(const PlacedScan& scan, double resolution, double max_range) {
  octomap::Pointcloud cloud;
  cloud.reserve(scan.points.size());
  for (const auto& p : scan.points) cloud.push_back(p.x(), p.y(), p.z());
  const octomap::point3d origin(scan.origin.x(), scan.origin.y(), scan.origin.z());
  octomap::OcTree scratch(resolution);
  ScanUpdate update;
  scratch.computeDiscreteUpdate(cloud, origin, update.free, update.occupied, max_range);
  return update;
}

// Adds one scan's update to the tree, free voxels first, as insertPointCloud does.
void ApplyScanUpdate(const ScanUpdate& update, octomap::OcTree& tree) {
  for (const octomap::OcTreeKey& key : update.free) tree.updateNode(key, false, /*lazy_eval=*/true);
  for (const octomap::OcTreeKey& key : update.occupied) {
    tree.updateNode(key, true, /*lazy_eval=*/true);
  }
}

// The updates of scans [begin, end), computed on up to `workers` threads.
std::vector<ScanUpdate> ComputeScanUpdates(const std::vector<PlacedScan>& scans, size_t begin,
                                           size_t end, double resolution, double max_range,
                                           int workers) {
  std::vector<ScanUpdate> updates(end - begin);
  (void)ParallelFor(end - begin, workers, [&](size_t i) {
    updates[i] = ComputeScanUpdate(scans[begin + i], resolution, max_range);
    return Status::Ok();
  });
  return updates;
}

}  // namespace

StatusOr<std::unique_ptr<octomap::OcTree>> BuildSessionOctree(const std::vector<PlacedScan>& scans,
                                                              const OctreeOptions& options,
                                                              int workers) {
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgument("octree options: " + why);
  for (const auto& scan : scans) {
    if (!scan.origin.allFinite()) return InvalidArgument("a scan origin is not finite");
  }
  auto tree = std::make_unique<octomap::OcTree>(options.resolution);
  tree->setProbHit(options.prob_hit);
  tree->setProbMiss(options.prob_miss);
  tree->setClampingThresMin(options.clamping_min);
  tree->setClampingThresMax(options.clamping_max);
  // With several workers, the rays of the next batch of scans are traced while this batch
  // updates the tree. Scans update the tree in their order either way, so the tree is the
  // one inserting them one by one gives.
  const int threads = WorkerCount(workers);
  const size_t batch = static_cast<size_t>(4 * threads);
  auto compute = [&](size_t begin) {
    return ComputeScanUpdates(scans, begin, std::min(begin + batch, scans.size()),
                              options.resolution, options.max_range, threads);
  };
  std::vector<ScanUpdate> current = compute(0);
  for (size_t begin = 0; begin < scans.size(); begin += batch) {
    const size_t next_begin = begin + batch;
    const bool more = next_begin < scans.size();
    std::future<std::vector<ScanUpdate>> next;
    if (more && threads > 1) next = std::async(std::launch::async, compute, next_begin);
    for (const ScanUpdate& update : current) ApplyScanUpdate(update, *tree);
    if (next.valid()) {
      current = next.get();
    } else {
      current = more ? compute(next_begin) : std::vector<ScanUpdate>{};
    }
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

namespace {

// The first lines of OctoMap's two file formats: `.ot` (full log-odds, AbstractOcTree::write)
// and `.bt` (occupied/free only, writeBinaryConst).
constexpr std::string_view kFullHeader = "# Octomap OcTree file";
constexpr std::string_view kBinaryHeader = "# Octomap OcTree binary file";

// The header liboctomap's writeBinaryConst writes before a tree's data (which it follows
// with a " done." line on stderr).
void WriteBinaryOctreeHeader(const octomap::OcTree& tree, std::ostream& out) {
  out << kBinaryHeader
      << "\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
      << "id " << tree.getTreeType() << "\nsize " << tree.size() << "\nres " << tree.getResolution()
      << "\ndata\n";
}

struct OctreeHeader {
  bool binary = false;  // .bt, else .ot
  std::string id;
  size_t size = 0;
  double resolution = 0;
};

// Reads an OctoMap header up to and including its "data" line, as AbstractOcTree::read and
// readBinary do, but returns what is wrong instead of printing it: liboctomap's own readers
// write "Reading octree type ..." and "Done (N nodes)" to stderr on every call (its Debian
// build keeps the debug output), which filled exomapd's log on every GetChanges.
StatusOr<OctreeHeader> ReadOctreeHeader(std::istream& in) {
  OctreeHeader header;
  std::string line;
  std::getline(in, line);
  if (line.rfind(kBinaryHeader, 0) == 0) {
    header.binary = true;
  } else if (line.rfind(kFullHeader, 0) != 0) {
    return InvalidArgument("octree bytes are not an OctoMap .ot or .bt stream");
  }
  std::string token;
  while (in >> token) {
    if (token == "data") {
      std::getline(in, line);  // the rest of the "data" line
      if (header.id.empty() || !(header.resolution > 0)) break;
      return header;
    }
    if (token == "id") {
      in >> header.id;
    } else if (token == "size") {
      in >> header.size;
    } else if (token == "res") {
      in >> header.resolution;
    } else {
      std::getline(in, line);  // a comment or a keyword OctoMap would skip too
    }
  }
  return InvalidArgument("octree header lacks id, a positive res or its data line");
}

}  // namespace

std::string SerializeOctree(const octomap::OcTree& tree) {
  std::ostringstream out;
  tree.write(out);  // prints nothing, unlike liboctomap's readers and writeBinaryConst
  return out.str();
}

StatusOr<std::unique_ptr<octomap::OcTree>> DeserializeOctree(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  StatusOr<OctreeHeader> header = ReadOctreeHeader(in);
  if (!header.ok()) return header.status();
  if (header->id != "OcTree") {
    return InvalidArgument("octree bytes hold a " + header->id + ", expected an OcTree");
  }
  auto tree = std::make_unique<octomap::OcTree>(header->resolution);
  if (header->size > 0 && !in.good()) return InvalidArgument("octree bytes end before the data");
  if (header->size > 0) {
    if (header->binary) {
      tree->readBinaryData(in);
    } else {
      tree->readData(in);
    }
  }
  if (in.bad() || (header->size > 0 && in.fail()) || tree->size() != header->size) {
    return InvalidArgument("octree bytes end early or hold " + std::to_string(tree->size()) +
                           " nodes where the header says " + std::to_string(header->size));
  }
  return tree;
}

std::string ExportBinaryOctree(const octomap::OcTree& tree) {
  std::ostringstream out;
  WriteBinaryOctreeHeader(tree, out);
  tree.writeBinaryData(out);
  return out.str();
}

std::vector<Eigen::Vector3f> OccupiedVoxelCenters(const octomap::OcTree& tree) {
  std::vector<Eigen::Vector3f> centers;
  ForEachOccupiedVoxel(tree, [&](const octomap::OcTreeKey& key) {
    const octomap::point3d c = tree.keyToCoord(key);
    centers.emplace_back(c.x(), c.y(), c.z());
  });
  return centers;
}

}  // namespace exomap::core::change
