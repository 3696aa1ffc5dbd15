#include "storage/prepared_keyframe.h"

#include <cstring>
#include <string_view>

#include "core/store/cloud_blob.h"

namespace exomap::storage {
namespace {

// Each blob: kind (1 byte), compressed (1 byte), vertex id and original size (8 bytes each,
// host order: the bytes never leave this process), then the checksum and the stored bytes,
// each after its length (8 bytes).
void PutU64(uint64_t v, std::string* out) { out->append(reinterpret_cast<const char*>(&v), 8); }

void PutBytes(std::string_view bytes, std::string* out) {
  PutU64(bytes.size(), out);
  out->append(bytes);
}

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  bool done() const { return at_ == bytes_.size(); }
  bool U8(uint8_t* v) {
    if (bytes_.size() - at_ < 1) return false;
    *v = static_cast<uint8_t>(bytes_[at_++]);
    return true;
  }
  bool U64(uint64_t* v) {
    if (bytes_.size() - at_ < 8) return false;
    std::memcpy(v, bytes_.data() + at_, 8);
    at_ += 8;
    return true;
  }
  bool Bytes(std::string* out) {
    uint64_t size = 0;
    if (!U64(&size) || bytes_.size() - at_ < size) return false;
    out->assign(bytes_, at_, size);
    at_ += size;
    return true;
  }

 private:
  const std::string& bytes_;
  size_t at_ = 0;
};

core::Status Damaged() {
  return core::DataLoss("an upload's prepared keyframe is damaged (its temporary file?)");
}

}  // namespace

core::Status EncodeKeyframe(const core::Keyframe& k, std::vector<EncodedBlob>* blobs,
                            int64_t* blob_bytes) {
  const std::string cloud = core::EncodeCloudBlob(k.cloud);  // compressed copy kept, not this
  const std::pair<core::BlobKind, std::string_view> parts[] = {
      {core::BlobKind::kColor, k.color_png},
      {core::BlobKind::kDepth, k.depth_png},
      {core::BlobKind::kRight, k.right_png},
      {core::BlobKind::kCloud, cloud}};
  for (const auto& [kind, bytes] : parts) {
    if (bytes.empty()) continue;
    core::StatusOr<EncodedBlob> blob = EncodeBlob(k.vertex_id, kind, bytes);
    if (!blob.ok()) return blob.status();
    *blob_bytes += static_cast<int64_t>(blob->stored().size());
    blobs->push_back(std::move(blob).value());
  }
  return core::Status::Ok();
}

core::StatusOr<std::string> PrepareKeyframe(const core::Keyframe& k) {
  std::vector<EncodedBlob> blobs;
  int64_t blob_bytes = 0;
  EXOMAP_RETURN_IF_ERROR(EncodeKeyframe(k, &blobs, &blob_bytes));
  std::string out;
  for (const EncodedBlob& blob : blobs) {
    out.push_back(static_cast<char>(blob.kind));
    out.push_back(blob.compressed ? 1 : 0);
    PutU64(static_cast<uint64_t>(blob.vertex_id), &out);
    PutU64(static_cast<uint64_t>(blob.size), &out);
    PutBytes(blob.checksum, &out);
    PutBytes(blob.stored(), &out);
  }
  return out;
}

core::StatusOr<std::vector<EncodedBlob>> ParsePreparedKeyframe(const std::string& prepared) {
  std::vector<EncodedBlob> blobs;
  Reader in(prepared);
  while (!in.done()) {
    EncodedBlob blob;
    uint8_t kind = 0, compressed = 0;
    uint64_t vertex_id = 0, size = 0;
    if (!in.U8(&kind) || !in.U8(&compressed) || !in.U64(&vertex_id) || !in.U64(&size) ||
        !in.Bytes(&blob.checksum) || !in.Bytes(&blob.owned)) {
      return Damaged();
    }
    if (kind > static_cast<uint8_t>(core::BlobKind::kCloud) || compressed > 1) return Damaged();
    blob.kind = static_cast<core::BlobKind>(kind);
    blob.vertex_id = static_cast<int64_t>(vertex_id);
    blob.size = static_cast<int64_t>(size);
    blob.codec = compressed == 1 ? "zlib" : "raw";
    // The bytes are in `owned` whatever the codec, and stored() reads `owned` when
    // `compressed` is set: a raw blob parsed here has no other owner of its bytes.
    blob.compressed = true;
    blobs.push_back(std::move(blob));
  }
  return blobs;
}

}  // namespace exomap::storage
