#include "server/auth/token_table.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>

#include <sstream>

#include "core/common/file_bytes.h"
#include "server/client_text.h"

namespace exomap::server::auth {
namespace {

constexpr std::string_view kCertificatePrefix = "cn:";

std::vector<std::string> SplitFields(std::string_view line) {
  std::istringstream in{std::string(line)};
  std::vector<std::string> fields;
  for (std::string field; in >> field;) fields.push_back(field);
  return fields;
}

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The digest written as 64 hex digits, or nullopt when `hex` is not that.
std::optional<Sha256Digest> ParseDigest(const std::string& hex) {
  Sha256Digest digest{};
  if (hex.size() != 2 * digest.size()) return std::nullopt;
  for (size_t i = 0; i < digest.size(); ++i) {
    const int high = HexValue(hex[2 * i]), low = HexValue(hex[2 * i + 1]);
    if (high < 0 || low < 0) return std::nullopt;
    digest[i] = static_cast<uint8_t>(high * 16 + low);
  }
  return digest;
}

}  // namespace

Sha256Digest Sha256(std::string_view data) {
  Sha256Digest digest{};
  unsigned int length = 0;
  EVP_Digest(data.data(), data.size(), digest.data(), &length, EVP_sha256(), nullptr);
  return digest;
}

core::StatusOr<TokenTable> TokenTable::Parse(std::string_view text, const std::string& source) {
  TokenTable table;
  int line_number = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++line_number;
    const std::string where = source + ":" + std::to_string(line_number);
    EXOMAP_RETURN_IF_ERROR(table.AddLine(text.substr(start, end - start), where));
    start = end + 1;
  }
  return table;
}

core::StatusOr<TokenTable> TokenTable::Load(const std::string& path) {
  core::StatusOr<std::string> text = core::ReadFileBytes(path);
  if (!text.ok()) return core::FailedPrecondition("auth.tokens_file: cannot read " + path);
  return Parse(*text, path);
}

core::Status TokenTable::AddLine(std::string_view line, const std::string& where) {
  const std::vector<std::string> fields = SplitFields(line);
  if (fields.empty() || fields[0][0] == '#') return core::Status::Ok();
  if (fields.size() != 3) {
    return core::InvalidArgument(
        where + ": expected 'ROLE NAME SHA256HEX' or 'ROLE NAME cn:COMMONNAME', got " +
        std::to_string(fields.size()) + " fields");
  }
  const std::optional<Role> role = ParseRole(fields[0]);
  if (!role) {
    return core::InvalidArgument(where + ": unknown role '" + ClientText(fields[0]) +
                                 "' (controller, uploader or admin)");
  }
  const Identity identity{*role, fields[1]};
  for (const TokenEntry& t : tokens_) {
    if (t.identity.name == identity.name)
      return core::InvalidArgument(where + ": name '" + identity.name + "' given twice");
  }
  for (const CertificateEntry& c : certificates_) {
    if (c.identity.name == identity.name)
      return core::InvalidArgument(where + ": name '" + identity.name + "' given twice");
  }
  const std::string& credential = fields[2];
  if (credential.compare(0, kCertificatePrefix.size(), kCertificatePrefix) == 0) {
    const std::string cn = credential.substr(kCertificatePrefix.size());
    if (cn.empty()) return core::InvalidArgument(where + ": empty common name after 'cn:'");
    if (FindCertificate(cn))
      return core::InvalidArgument(where + ": common name '" + cn + "' given twice");
    certificates_.push_back({identity, cn});
    return core::Status::Ok();
  }
  const std::optional<Sha256Digest> hash = ParseDigest(credential);
  if (!hash) {
    return core::InvalidArgument(where +
                                 ": the third field must be the token's SHA-256 as 64 hex "
                                 "digits (sha256sum) or cn:COMMONNAME");
  }
  for (const TokenEntry& t : tokens_) {
    if (t.hash == *hash) return core::InvalidArgument(where + ": this token hash is given twice");
  }
  tokens_.push_back({identity, *hash});
  return core::Status::Ok();
}

std::optional<Identity> TokenTable::FindToken(std::string_view token) const {
  const Sha256Digest hash = Sha256(token);
  const TokenEntry* found = nullptr;
  for (const TokenEntry& entry : tokens_) {  // no early exit: every entry is compared
    const bool equal = CRYPTO_memcmp(entry.hash.data(), hash.data(), hash.size()) == 0;
    if (equal) found = &entry;
  }
  if (!found) return std::nullopt;
  return found->identity;
}

std::optional<Identity> TokenTable::FindCertificate(std::string_view common_name) const {
  for (const CertificateEntry& entry : certificates_) {
    if (entry.common_name == common_name) return entry.identity;
  }
  return std::nullopt;
}

}  // namespace exomap::server::auth
