// The auth pieces on their own: the tokens file parser, the policy table against every
// method of every service in proto/, the role check and its messages, reloading, the audit
// log and the client-text helper. The daemon with TLS is tested by security_test.py.

#include <gmock/gmock.h>
#include <google/protobuf/descriptor.pb.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>
#include <set>
#include <sstream>

#include "server/auth/audit_log.h"
#include "server/auth/authorizer.h"
#include "server/auth/method_policy.h"
#include "server/auth/token_table.h"
#include "server/client_text.h"
#include "server/config.h"

namespace exomap::server::auth {
namespace {

using ::testing::HasSubstr;

std::string Hex(const Sha256Digest& digest) {
  std::string out;
  char byte[3];
  for (uint8_t b : digest) {
    std::snprintf(byte, sizeof(byte), "%02x", b);
    out += byte;
  }
  return out;
}

std::string Line(const std::string& role, const std::string& name, const std::string& token) {
  return role + " " + name + " " + Hex(Sha256(token)) + "\n";
}

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("exomap-auth-test-" + std::to_string(getpid()) + "-" + name);
}

void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::trunc) << text;
}

TEST(Sha256Test, MatchesTheKnownDigest) {
  EXPECT_EQ(Hex(Sha256("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(TokenTableTest, ReadsTokensCertificatesCommentsAndBlankLines) {
  const std::string text = "# exomap tokens\n\n" + Line("controller", "exo-7", "c-token") + "  " +
                           Line("admin", "ops", "a-token") + "uploader recorder cn:recorder.lab\n";
  core::StatusOr<TokenTable> table = TokenTable::Parse(text, "tokens.txt");
  ASSERT_TRUE(table.ok()) << table.status().ToString();
  EXPECT_EQ(table->token_count(), 2u);
  EXPECT_EQ(table->certificate_count(), 1u);
  std::optional<Identity> exo = table->FindToken("c-token");
  ASSERT_TRUE(exo);
  EXPECT_EQ(exo->name, "exo-7");
  EXPECT_EQ(exo->role, Role::kController);
  EXPECT_EQ(table->FindToken("a-token")->role, Role::kAdmin);
  EXPECT_FALSE(table->FindToken("c-token "));
  EXPECT_FALSE(table->FindToken(""));
  EXPECT_EQ(table->FindCertificate("recorder.lab")->role, Role::kUploader);
  EXPECT_FALSE(table->FindCertificate("recorder.lab.evil"));
}

TEST(TokenTableTest, UppercaseHexIsAccepted) {
  std::string hex = Hex(Sha256("t"));
  for (char& c : hex) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  core::StatusOr<TokenTable> table = TokenTable::Parse("admin a " + hex, "f");
  ASSERT_TRUE(table.ok());
  EXPECT_TRUE(table->FindToken("t"));
}

TEST(TokenTableTest, ABadLineIsAnErrorNamingTheFileAndLine) {
  const std::string good = Line("admin", "ops", "a");
  auto error = [&](const std::string& bad) {
    return TokenTable::Parse(good + "# comment\n" + bad, "tokens.txt").status().message();
  };
  EXPECT_THAT(error("root x " + Hex(Sha256("b"))), HasSubstr("tokens.txt:3: unknown role 'root'"));
  EXPECT_THAT(error("admin x"), HasSubstr("tokens.txt:3: expected 'ROLE NAME SHA256HEX'"));
  EXPECT_THAT(error("admin x y z w"), HasSubstr("tokens.txt:3:"));
  EXPECT_THAT(error("admin x abc123"), HasSubstr("tokens.txt:3: the third field must be"));
  EXPECT_THAT(error("admin x " + std::string(64, 'g')), HasSubstr("tokens.txt:3:"));
  EXPECT_THAT(error(Line("controller", "ops", "b")), HasSubstr("tokens.txt:3: name 'ops'"));
  EXPECT_THAT(error(Line("controller", "other", "a")), HasSubstr("tokens.txt:3: this token hash"));
  EXPECT_THAT(error("admin x cn:"), HasSubstr("tokens.txt:3: empty common name"));
  const std::string escaped = error("\x1b[31mroot x " + Hex(Sha256("b")));
  EXPECT_THAT(escaped, HasSubstr("unknown role '\\x1b[31mroot'"));
}

TEST(TokenTableTest, AMissingFileIsAnErrorNamingIt) {
  EXPECT_THAT(TokenTable::Load("/nonexistent/tokens").status().message(),
              HasSubstr("/nonexistent/tokens"));
}

// Every method of every service declared in proto/ (descriptor set made by protoc at build
// time from all of proto/**/*.proto), as "/package.Service/Method".
std::set<std::string> MethodsInProtos() {
  std::ifstream in(EXOMAP_PROTO_DESCRIPTORS, std::ios::binary);
  google::protobuf::FileDescriptorSet set;
  EXPECT_TRUE(set.ParseFromIstream(&in)) << EXOMAP_PROTO_DESCRIPTORS;
  std::set<std::string> methods;
  for (const auto& file : set.file()) {
    for (const auto& service : file.service()) {
      for (const auto& method : service.method()) {
        methods.insert("/" + file.package() + "." + service.name() + "/" + method.name());
      }
    }
  }
  return methods;
}

TEST(MethodPolicyTest, EveryMethodOfEveryServiceHasExactlyOnePolicy) {
  const std::set<std::string> methods = MethodsInProtos();
  ASSERT_GE(methods.size(), 17u);  // exomap.v1's 17 RPCs, health, reflection
  for (const std::string& method : methods) {
    EXPECT_TRUE(FindMethodPolicy(method))
        << method << " has no entry in server/auth/method_policy.cc";
  }
  std::set<std::string_view> seen;
  for (const MethodPolicy& policy : MethodPolicies()) {
    EXPECT_TRUE(methods.count(std::string(policy.method))) << policy.method << " is in no proto";
    EXPECT_TRUE(seen.insert(policy.method).second) << policy.method << " is listed twice";
  }
}

TEST(MethodPolicyTest, OnlyGrpcsOwnServicesAreOpenAndTheAdminCallsNeedAdmin) {
  for (const MethodPolicy& policy : MethodPolicies()) {
    if (policy.method.rfind("/exomap.", 0) == 0) EXPECT_FALSE(policy.open) << policy.method;
    if (policy.method.rfind("/exomap.v1.AdminService/", 0) == 0) {
      EXPECT_EQ(policy.role, Role::kAdmin) << policy.method;
    }
  }
  EXPECT_EQ(FindMethodPolicy("/exomap.v1.MapService/PlanPath")->role, Role::kController);
  EXPECT_EQ(FindMethodPolicy("/exomap.v1.SessionService/UploadSession")->role, Role::kUploader);
  EXPECT_FALSE(FindMethodPolicy("/exomap.v1.MapService/Nothing"));
}

class AuthorizerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = TempPath("tokens");
    WriteFile(path_, Line("controller", "exo", "c") + Line("uploader", "rec", "u") +
                         Line("admin", "ops", "a") + "controller cam cn:exo-cam\n");
    auto authorizer = Authorizer::FromFile(path_.string());
    ASSERT_TRUE(authorizer.ok()) << authorizer.status().ToString();
    authorizer_ = std::move(authorizer).value();
  }
  void TearDown() override { std::filesystem::remove(path_); }

  Decision Call(const std::string& method, std::optional<std::string> authorization,
                std::optional<std::string> cn = std::nullopt) {
    return authorizer_->Check(method, authorization, cn);
  }

  std::filesystem::path path_;
  std::unique_ptr<Authorizer> authorizer_;
};

TEST_F(AuthorizerTest, RolesDecideAndMessagesNameTheRoleNeeded) {
  const std::string rollback = "/exomap.v1.AdminService/Rollback";
  Decision d = Call(rollback, "Bearer c");
  EXPECT_EQ(d.status.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(d.status.error_message(), "Rollback needs the admin role; this token has controller");
  EXPECT_EQ(d.who, "exo");
  d = Call(rollback, "Bearer a");
  EXPECT_TRUE(d.allowed());
  EXPECT_EQ(d.who, "ops");
  d = Call(rollback, std::nullopt);
  EXPECT_EQ(d.status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_THAT(d.status.error_message(), HasSubstr("Rollback needs the admin role"));
  EXPECT_EQ(Call(rollback, "Bearer nope").status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(Call(rollback, "Basic a").status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(Call(rollback, "bearer a").allowed());

  EXPECT_TRUE(Call("/exomap.v1.MapService/PlanPath", "Bearer c").allowed());
  EXPECT_TRUE(Call("/exomap.v1.MapService/PlanPath", "Bearer a").allowed());
  EXPECT_EQ(Call("/exomap.v1.MapService/PlanPath", "Bearer u").status.error_message(),
            "PlanPath needs the controller role; this token has uploader");
  EXPECT_TRUE(Call("/exomap.v1.SessionService/UploadSession", "Bearer u").allowed());
  EXPECT_FALSE(Call("/exomap.v1.SessionService/UploadSession", "Bearer c").allowed());
  EXPECT_TRUE(Call("/grpc.health.v1.Health/Check", std::nullopt).allowed());
  EXPECT_EQ(Call("/exomap.v1.MapService/Unknown", "Bearer a").status.error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
}

TEST_F(AuthorizerTest, CertificatesGiveTheirRoleAndATokenDecidesAlone) {
  const std::string plan = "/exomap.v1.MapService/PlanPath";
  EXPECT_TRUE(Call(plan, std::nullopt, "exo-cam").allowed());
  EXPECT_EQ(
      Call("/exomap.v1.AdminService/Rollback", std::nullopt, "exo-cam").status.error_message(),
      "Rollback needs the admin role; this certificate has controller");
  EXPECT_EQ(Call(plan, std::nullopt, "stranger").status.error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(Call(plan, "Bearer wrong", "exo-cam").status.error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(Call("/exomap.v1.AdminService/Rollback", "Bearer a", "exo-cam").allowed());
}

TEST_F(AuthorizerTest, ReloadSwapsTokensAndABadFileKeepsTheOldOnes) {
  const std::string list = "/exomap.v1.AdminService/ListSessions";
  WriteFile(path_, Line("admin", "new-ops", "a2"));
  ASSERT_TRUE(authorizer_->Reload().ok());
  EXPECT_TRUE(Call(list, "Bearer a2").allowed());
  EXPECT_EQ(Call(list, "Bearer a").status.error_code(), grpc::StatusCode::UNAUTHENTICATED);

  WriteFile(path_, Line("admin", "x", "a3") + "superuser y " + Hex(Sha256("a4")) + "\n");
  core::Status bad = authorizer_->Reload();
  EXPECT_THAT(bad.message(), HasSubstr(path_.string() + ":2: unknown role 'superuser'"));
  EXPECT_TRUE(Call(list, "Bearer a2").allowed());
  EXPECT_FALSE(Call(list, "Bearer a3").allowed());

  std::filesystem::remove(path_);
  EXPECT_FALSE(authorizer_->Reload().ok());
  EXPECT_TRUE(Call(list, "Bearer a2").allowed());
}

TEST(AuthorizerDefaultTest, WithoutATokensFileEveryoneMayCallEverything) {
  Authorizer open;
  EXPECT_FALSE(open.enabled());
  EXPECT_TRUE(open.Check("/exomap.v1.AdminService/Rollback", std::nullopt, std::nullopt).allowed());
  EXPECT_TRUE(open.Check("/exomap.v1.AdminService/Rollback", "Bearer x", std::nullopt).allowed());
  EXPECT_TRUE(open.Reload().ok());
}

TEST(AuditLogTest, AppendsOneEscapedLinePerRecord) {
  const std::filesystem::path path = TempPath("audit.log");
  std::filesystem::remove(path);
  {
    auto log = AuditLog::Open(path.string());
    ASSERT_TRUE(log.ok());
    (*log)->Write(
        {"Rollback", "to_version=0", "ops", Role::kAdmin, "ipv4:127.0.0.1:1", grpc::Status::OK});
    (*log)->Write({"DeleteSession", "id=" + std::string(1000, 'x') + "\n\x1b[2J", "",
                   Role::kController, "ipv4:127.0.0.1:2",
                   grpc::Status(grpc::StatusCode::PERMISSION_DENIED, "needs admin")});
  }
  std::ifstream in(path);
  std::string first, second, third;
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_FALSE(std::getline(in, third));
  EXPECT_THAT(first, HasSubstr("rpc=Rollback arg=\"to_version=0\" who=\"ops\" role=admin "
                               "peer=\"ipv4:127.0.0.1:1\" status=OK"));
  EXPECT_THAT(second, HasSubstr("status=PERMISSION_DENIED message=\"needs admin\""));
  EXPECT_THAT(second, HasSubstr("...(1008 bytes)"));
  EXPECT_THAT(second, HasSubstr("who=\"-\" role=controller"));
  EXPECT_EQ(second.find('\x1b'), std::string::npos);
  EXPECT_LT(second.size(), 400u);
  EXPECT_EQ(DefaultAuditLogPath("/var/lib/exomap/exomap.db"), "/var/lib/exomap/exomap.audit.log");
  std::filesystem::remove(path);
}

// Lines in a file, one a string.
std::vector<std::string> LinesOf(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(AuditLogTest, RotatesPastItsBoundKeepingTheNewestFiles) {
  const std::filesystem::path path = TempPath("rotated.audit.log");
  const auto numbered = [&](int k) {
    return std::filesystem::path(path.string() + "." + std::to_string(k));
  };
  for (int k = 0; k <= 3; ++k) std::filesystem::remove(k ? numbered(k) : path);
  const AuditRecord record{"Rollback", "to_version=1", "ops", Role::kAdmin, "ipv4:127.0.0.1:1",
                           grpc::Status::OK};
  {
    auto log = AuditLog::Open(path.string(), {.max_bytes = 400, .keep = 2});
    ASSERT_TRUE(log.ok());
    for (int i = 0; i < 12; ++i) {
      AuditRecord r = record;
      r.argument = "to_version=" + std::to_string(i);
      (*log)->Write(r);
    }
  }
  // Every file is within its bound, only `keep` rotated files remain, and the newest lines
  // are in PATH, the ones before in PATH.1, with none lost between them.
  ASSERT_TRUE(std::filesystem::exists(numbered(1)));
  ASSERT_TRUE(std::filesystem::exists(numbered(2)));
  EXPECT_FALSE(std::filesystem::exists(numbered(3)));
  for (const auto& file : {path, numbered(1), numbered(2)}) {
    EXPECT_LE(std::filesystem::file_size(file), 400u) << file;
  }
  const std::vector<std::string> newest = LinesOf(path), before = LinesOf(numbered(1));
  ASSERT_FALSE(newest.empty());
  ASSERT_FALSE(before.empty());
  EXPECT_THAT(newest.back(), HasSubstr("arg=\"to_version=11\""));
  const size_t n = before.size() + newest.size();
  EXPECT_THAT(before.front(), HasSubstr("arg=\"to_version=" + std::to_string(12 - n) + "\""));
  for (int k = 0; k <= 2; ++k) std::filesystem::remove(k ? numbered(k) : path);
}

TEST(AuditLogTest, ReopenFollowsAnOutsideRotation) {
  const std::filesystem::path path = TempPath("reopened.audit.log");
  const std::filesystem::path moved = path.string() + ".moved";
  std::filesystem::remove(path);
  std::filesystem::remove(moved);
  auto log = AuditLog::Open(path.string(), {.max_bytes = 0, .keep = 0});
  ASSERT_TRUE(log.ok());
  const AuditRecord record{"Rollback", "to_version=1", "ops", Role::kAdmin, "peer",
                           grpc::Status::OK};
  (*log)->Write(record);
  std::filesystem::rename(path, moved);  // what logrotate does before its postrotate SIGHUP
  (*log)->Write(record);                 // still the moved file: it is open
  ASSERT_TRUE((*log)->Reopen().ok());
  (*log)->Write(record);
  EXPECT_EQ(LinesOf(moved).size(), 2u);
  EXPECT_EQ(LinesOf(path).size(), 1u);
  std::filesystem::remove(path);
  std::filesystem::remove(moved);
}

TEST(ClientTextTest, TruncatesAndEscapes) {
  EXPECT_EQ(ClientText("plain id-1"), "plain id-1");
  EXPECT_EQ(ClientText("a\nb\x1b[0m\"\\"), "a\\nb\\x1b[0m\\\"\\\\");
  EXPECT_EQ(ClientText(std::string(200, 'y'), 4), "yyyy...(200 bytes)");
  EXPECT_EQ(ClientText("\xc3\xa9"), "\\xc3\\xa9");
}

TEST(SecurityConfigTest, KeysAreReadAndBadOnesNamed) {
  const std::filesystem::path path = TempPath("cfg.yaml");
  WriteFile(path,
            "tls:\n  cert: /c.pem\n  key: /k.pem\n  client_ca: /ca.pem\n"
            "auth:\n  tokens_file: /t\n  audit_log: /a.log\nlisten: 0.0.0.0:5000\n");
  ServerConfig config;
  ASSERT_TRUE(LoadConfigFile(path.string(), &config).ok());
  EXPECT_EQ(config.tls.cert, "/c.pem");
  EXPECT_EQ(config.tls.key, "/k.pem");
  EXPECT_EQ(config.tls.client_ca, "/ca.pem");
  EXPECT_EQ(config.auth.tokens_file, "/t");
  EXPECT_EQ(config.auth.audit_log, "/a.log");
  EXPECT_TRUE(ValidateConfig(config).ok());

  WriteFile(path, "tls:\n  certificate: /c.pem\n");
  EXPECT_THAT(LoadConfigFile(path.string(), &config).message(), HasSubstr("'tls.certificate'"));
  WriteFile(path, "auth: /t\n");
  EXPECT_THAT(LoadConfigFile(path.string(), &config).message(),
              HasSubstr("'auth' must be a mapping"));
  WriteFile(path, "auth:\n  tokens_file: \"\"\n");
  EXPECT_THAT(LoadConfigFile(path.string(), &config).message(), HasSubstr("auth.tokens_file"));
  std::filesystem::remove(path);
}

TEST(SecurityConfigTest, OnlyLoopbackMayServeWithoutTlsAndTokens) {
  for (const char* host : {"127.0.0.1", "127.1.2.3", "localhost", "[::1]"}) {
    EXPECT_TRUE(IsLoopbackHost(host)) << host;
  }
  for (const char* host : {"0.0.0.0", "192.168.1.20", "[::]", "exomap.lab", "128.0.0.1", ""}) {
    EXPECT_FALSE(IsLoopbackHost(host)) << host;
  }
  ServerConfig config;
  config.listen = "0.0.0.0:50051";
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("both TLS"));
  config.tls.cert = "/c";
  config.tls.key = "/k";
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("auth.tokens_file"));
  config.auth.tokens_file = "/t";
  EXPECT_TRUE(ValidateConfig(config).ok());
  config.tls.key.clear();
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("together"));
  config = ServerConfig();
  config.tls.client_ca = "/ca";
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("tls.client_ca needs"));
  config = ServerConfig();
  config.auth.tokens_file = "/t";  // tokens without TLS on loopback: allowed
  EXPECT_TRUE(ValidateConfig(config).ok());
}

}  // namespace
}  // namespace exomap::server::auth
