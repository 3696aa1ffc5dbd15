// Feeds client::ReadBundle (session.yaml, graph.g2o, labels.csv, vertex_times.csv and every
// keyframe's PNGs and cloud.ply) a bundle unpacked from the input (bundle_parts.h) into a
// folder of this process. The reader must return an error or a session, never crash.

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "bundle_parts.h"
#include "client/bundle/bundle.h"

namespace {

// The scratch folder's path as plain bytes, so that the exit handler that removes it does not
// depend on the order in which static objects are destroyed.
char scratch_path[4096];

// A folder of this process, made once and reused by every input: under /dev/shm when there
// is one (a bundle is some 15 files, written per input: 8x the executions of a disk), else
// under $TMPDIR or /tmp.
const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec) && access("/dev/shm", W_OK) == 0
                                     ? std::filesystem::path("/dev/shm")
                                     : std::filesystem::temp_directory_path();
    std::string pattern = (base / "exomap-fuzz-bundle-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr || pattern.size() >= sizeof(scratch_path)) std::abort();
    pattern.copy(scratch_path, sizeof(scratch_path) - 1);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_path, ignored);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path bundle = ScratchDir() / "b";
  std::filesystem::remove_all(bundle);
  std::filesystem::create_directories(bundle);
  for (const auto& [name, bytes] :
       exomap::fuzz::SplitBundleParts({reinterpret_cast<const char*>(data), size})) {
    const std::filesystem::path file = bundle / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  (void)exomap::client::ReadBundle(bundle);
  return 0;
}
