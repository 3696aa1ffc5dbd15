#include "storage/session_digest.h"

#include <openssl/evp.h>

#include <algorithm>
#include <bit>
#include <memory>
#include <string_view>

namespace exomap::storage {
namespace {

// Feeds a canonical byte form to SHA-256: integers as 8 little-endian bytes, doubles and
// floats as their IEEE bits, strings and sequences prefixed by their length.
class Hasher {
 public:
  Hasher() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    ok_ = ctx_ != nullptr && EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) == 1;
  }

  void Bytes(const void* data, size_t size) {
    if (ok_ && size > 0) ok_ = EVP_DigestUpdate(ctx_.get(), data, size) == 1;
  }
  void U64(uint64_t v) {
    unsigned char b[8];
    for (int i = 0; i < 8; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
    Bytes(b, 8);
  }
  void I64(int64_t v) { U64(static_cast<uint64_t>(v)); }
  void F64(double v) { U64(std::bit_cast<uint64_t>(v)); }
  void F32(float v) {
    uint32_t bits = std::bit_cast<uint32_t>(v);
    unsigned char b[4];
    for (int i = 0; i < 4; ++i) b[i] = static_cast<unsigned char>(bits >> (8 * i));
    Bytes(b, 4);
  }
  void Str(std::string_view s) {
    U64(s.size());
    Bytes(s.data(), s.size());
  }
  void PoseBytes(const core::Pose& pose) {
    for (int k = 0; k < 3; ++k) F64(pose.translation[k]);
    const Eigen::Vector4d& q = pose.rotation.coeffs();  // x, y, z, w
    for (int k = 0; k < 4; ++k) F64(q[k]);
  }

  // Returns the hex digest, or an empty string if OpenSSL failed (out of memory).
  std::string HexDigest() {
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    if (!ok_ || EVP_DigestFinal_ex(ctx_.get(), digest, &length) != 1) return std::string();
    static const char kHex[] = "0123456789abcdef";
    std::string hex;
    for (unsigned int i = 0; i < length; ++i) {
      hex.push_back(kHex[digest[i] >> 4]);
      hex.push_back(kHex[digest[i] & 0xf]);
    }
    return hex;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx_;
  bool ok_ = false;
};

void HashHeader(const core::SessionHeader& h, Hasher* out) {
  out->Str(h.id);
  out->Str(h.name);
  out->Str(h.device);
  out->I64(h.started_at_ms);
  const core::CameraCalibration& c = h.camera;
  out->I64(c.width);
  out->I64(c.height);
  for (double v : {c.fx, c.fy, c.cx, c.cy, c.depth_scale}) out->F64(v);
  out->PoseBytes(c.T_base_camera);
  out->F64(c.stereo_baseline);
  out->U64(h.vertices.size());
  for (const core::Vertex& v : h.vertices) {
    out->I64(v.id);
    out->F64(v.timestamp);
    out->PoseBytes(v.T_m_b);
    out->Str(v.label);
  }
  out->U64(h.edges.size());
  for (const core::Edge& e : h.edges) {
    out->I64(e.from);
    out->I64(e.to);
    out->PoseBytes(e.T_from_to);
    for (int i = 0; i < 36; ++i) out->F64(e.information(i / 6, i % 6));
    out->Str(core::EdgeKindName(e.kind));
  }
}

void HashKeyframe(const core::Keyframe& k, Hasher* out) {
  out->I64(k.vertex_id);
  out->Str(k.color_png);
  out->Str(k.depth_png);
  out->Str(k.right_png);
  out->U64(k.cloud.size());
  for (const Eigen::Vector3f& p : k.cloud) {
    for (int i = 0; i < 3; ++i) out->F32(p[i]);
  }
}

}  // namespace

class SessionDigester::Impl {
 public:
  Hasher hasher;
};

SessionDigester::SessionDigester(const core::SessionHeader& header, uint64_t keyframe_count)
    : impl_(std::make_unique<Impl>()) {
  impl_->hasher.Str("exomap-session-digest-v1");
  HashHeader(header, &impl_->hasher);
  impl_->hasher.U64(keyframe_count);
}

SessionDigester::~SessionDigester() = default;

void SessionDigester::Add(const core::Keyframe& keyframe) {
  HashKeyframe(keyframe, &impl_->hasher);
}

std::string SessionDigester::Finish() { return impl_->hasher.HexDigest(); }

std::string SessionDigest(const core::Session& session) {
  std::vector<const core::Keyframe*> sorted;
  sorted.reserve(session.keyframes.size());
  for (const core::Keyframe& k : session.keyframes) sorted.push_back(&k);
  // Stable, so keyframes sharing a vertex id (an invalid upload) still hash deterministically
  // for a given order.
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto* a, const auto* b) { return a->vertex_id < b->vertex_id; });
  SessionDigester digester(session.header, sorted.size());
  for (const core::Keyframe* k : sorted) digester.Add(*k);
  return digester.Finish();
}

}  // namespace exomap::storage
