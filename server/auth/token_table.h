#pragma once
// The tokens file (auth.tokens_file): who holds which role. One entry a line,
//   ROLE NAME SHA256HEX     a bearer token, stored as the SHA-256 of the token (64 hex digits)
//   ROLE NAME cn:COMMONNAME a client certificate, by its subject's common name (TLS with
//                           tls.client_ca, so the certificate was verified)
// ROLE is controller, uploader or admin; NAME names the holder in the audit log. Blank lines
// and lines starting with '#' are ignored.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"
#include "server/auth/roles.h"

namespace exomap::server::auth {

using Sha256Digest = std::array<uint8_t, 32>;

// SHA-256 of `data` (OpenSSL's libcrypto).
Sha256Digest Sha256(std::string_view data);

// Who a caller is once its token or certificate was recognised.
struct Identity {
  Role role = Role::kController;
  std::string name;
};

class TokenTable {
 public:
  // Parses a tokens file's text; `source` (the file name) prefixes errors, which name the
  // line ("tokens.txt:3: unknown role 'root'"). A NAME, hash or common name given twice is an error
  // too.
  static core::StatusOr<TokenTable> Parse(std::string_view text, const std::string& source);
  // Reads and parses the file at `path`.
  static core::StatusOr<TokenTable> Load(const std::string& path);

  // The holder of `token`, comparing its SHA-256 with every stored hash in constant time
  // (the time taken does not depend on which entry, if any, matches).
  std::optional<Identity> FindToken(std::string_view token) const;
  // The holder of a verified client certificate whose subject CN is `common_name`.
  std::optional<Identity> FindCertificate(std::string_view common_name) const;

  size_t token_count() const { return tokens_.size(); }
  size_t certificate_count() const { return certificates_.size(); }

 private:
  struct TokenEntry {
    Identity identity;
    Sha256Digest hash;
  };
  struct CertificateEntry {
    Identity identity;
    std::string common_name;
  };
  core::Status AddLine(std::string_view line, const std::string& where);

  std::vector<TokenEntry> tokens_;
  std::vector<CertificateEntry> certificates_;
};

}  // namespace exomap::server::auth
