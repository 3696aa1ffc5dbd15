#include "server/auth/authorizer.h"

#include <cctype>

#include "server/auth/method_policy.h"
#include "server/client_text.h"

namespace exomap::server::auth {
namespace {

constexpr std::string_view kBearer = "bearer ";

grpc::Status Unauthenticated(std::string_view method, const MethodPolicy& policy,
                             const std::string& why) {
  return grpc::Status(grpc::StatusCode::UNAUTHENTICATED, std::string(ShortMethodName(method)) +
                                                             " needs the " + RoleName(policy.role) +
                                                             " role: " + why);
}

// The token of "Bearer TOKEN" (scheme case-insensitive), or nullopt for any other form.
std::optional<std::string_view> BearerToken(std::string_view value) {
  if (value.size() <= kBearer.size()) return std::nullopt;
  for (size_t i = 0; i < kBearer.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(value[i])) != kBearer[i]) return std::nullopt;
  }
  return value.substr(kBearer.size());
}

}  // namespace

core::StatusOr<std::unique_ptr<Authorizer>> Authorizer::FromFile(const std::string& tokens_file) {
  core::StatusOr<TokenTable> table = TokenTable::Load(tokens_file);
  if (!table.ok()) return table.status();
  auto authorizer = std::make_unique<Authorizer>();
  authorizer->tokens_file_ = tokens_file;
  authorizer->table_ = std::make_shared<const TokenTable>(std::move(table).value());
  return authorizer;
}

core::Status Authorizer::Reload() {
  if (!enabled()) return core::Status::Ok();
  core::StatusOr<TokenTable> table = TokenTable::Load(tokens_file_);
  if (!table.ok()) return table.status();
  auto fresh = std::make_shared<const TokenTable>(std::move(table).value());
  std::lock_guard<std::mutex> lock(mutex_);
  table_ = std::move(fresh);
  return core::Status::Ok();
}

std::shared_ptr<const TokenTable> Authorizer::table() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return table_;
}

Decision Authorizer::Check(std::string_view method, std::optional<std::string_view> authorization,
                           std::optional<std::string_view> certificate_cn) const {
  const MethodPolicy* policy = FindMethodPolicy(method);
  if (!policy) {
    return {grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                         "method " + ClientText(method) + " has no access policy"),
            "", std::nullopt};
  }
  if (!enabled()) return {grpc::Status::OK, "anonymous", std::nullopt};
  const std::shared_ptr<const TokenTable> table = this->table();
  std::optional<Identity> identity;
  const char* credential = "this token";
  if (authorization) {
    const std::optional<std::string_view> token = BearerToken(*authorization);
    if (!token) {
      return {Unauthenticated(method, *policy, "authorization metadata must be 'Bearer TOKEN'"), "",
              std::nullopt};
    }
    identity = table->FindToken(*token);
    if (!identity) return {Unauthenticated(method, *policy, "unknown token"), "", std::nullopt};
  } else if (certificate_cn) {
    identity = table->FindCertificate(*certificate_cn);
    credential = "this certificate";
  }
  if (!identity) {
    if (policy->open) return {grpc::Status::OK, "anonymous", std::nullopt};
    return {
        Unauthenticated(method, *policy,
                        "send metadata 'authorization: Bearer TOKEN' with a token of that role"),
        certificate_cn ? "cn:" + ClientText(*certificate_cn) : "", std::nullopt};
  }
  if (!policy->open && !RoleAllows(identity->role, policy->role)) {
    return {
        grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                     std::string(ShortMethodName(method)) + " needs the " + RoleName(policy->role) +
                         " role; " + credential + " has " + RoleName(identity->role)),
        identity->name, identity->role};
  }
  return {grpc::Status::OK, identity->name, identity->role};
}

Decision AuthorizeCall(const Authorizer* authorizer, const grpc::ServerContext& rpc,
                       std::string_view method) {
  if (!authorizer) return Authorizer().Check(method, std::nullopt, std::nullopt);
  std::optional<std::string_view> authorization;
  const auto& metadata = rpc.client_metadata();
  if (auto it = metadata.find("authorization"); it != metadata.end()) {
    authorization = std::string_view(it->second.data(), it->second.size());
  }
  std::optional<std::string> cn;
  if (const std::shared_ptr<const grpc::AuthContext> context = rpc.auth_context();
      context && context->IsPeerAuthenticated()) {
    const std::vector<grpc::string_ref> names = context->FindPropertyValues("x509_common_name");
    if (!names.empty()) cn = std::string(names.front().data(), names.front().size());
  }
  return authorizer->Check(method, authorization,
                           cn ? std::optional<std::string_view>(*cn) : std::nullopt);
}

}  // namespace exomap::server::auth
