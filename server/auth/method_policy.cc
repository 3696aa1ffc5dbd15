#include "server/auth/method_policy.h"

namespace exomap::server::auth {

const std::vector<MethodPolicy>& MethodPolicies() {
  static const std::vector<MethodPolicy> kPolicies = {
      // What a controller needs to walk: the map, paths on it, and where it is. GetChanges
      // and ExportMap only read the map, as the rest of these do.
      {"/exomap.v1.MapService/PlanPath", false, Role::kController},
      {"/exomap.v1.MapService/WatchMap", false, Role::kController},
      {"/exomap.v1.MapService/GetElevationMap", false, Role::kController},
      {"/exomap.v1.MapService/GetTrajectory", false, Role::kController},
      {"/exomap.v1.MapService/Localize", false, Role::kController},
      {"/exomap.v1.MapService/TrackSession", false, Role::kController},
      {"/exomap.v1.MapService/GetChanges", false, Role::kController},
      {"/exomap.v1.MapService/ExportMap", false, Role::kController},
      // What a recorder needs: send a walk, follow its merge.
      {"/exomap.v1.SessionService/UploadSession", false, Role::kUploader},
      {"/exomap.v1.SessionService/GetSession", false, Role::kUploader},
      {"/exomap.v1.SessionService/WatchSession", false, Role::kUploader},
      // Changing or listing the store's history.
      {"/exomap.v1.AdminService/ListSessions", false, Role::kAdmin},
      {"/exomap.v1.AdminService/DeleteSession", false, Role::kAdmin},
      {"/exomap.v1.AdminService/ListVersions", false, Role::kAdmin},
      {"/exomap.v1.AdminService/Rollback", false, Role::kAdmin},
      {"/exomap.v1.AdminService/RemergeSession", false, Role::kAdmin},
      {"/exomap.v1.AdminService/RetrainVocabulary", false, Role::kAdmin},
      // gRPC's own services, served by the gRPC library: health says only SERVING or not
      // (probes carry no token); reflection describes the public API of proto/. Both are
      // reachable by any client that completed the TLS handshake.
      {"/grpc.health.v1.Health/Check", true, Role::kAdmin},
      {"/grpc.health.v1.Health/Watch", true, Role::kAdmin},
      {"/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", true, Role::kAdmin},
      {"/grpc.reflection.v1.ServerReflection/ServerReflectionInfo", true, Role::kAdmin},
  };
  return kPolicies;
}

const MethodPolicy* FindMethodPolicy(std::string_view method) {
  for (const MethodPolicy& policy : MethodPolicies()) {
    if (policy.method == method) return &policy;
  }
  return nullptr;
}

bool RoleAllows(Role held, Role needed) { return held == Role::kAdmin || held == needed; }

std::string_view ShortMethodName(std::string_view method) {
  const size_t slash = method.rfind('/');
  return slash == std::string_view::npos ? method : method.substr(slash + 1);
}

}  // namespace exomap::server::auth
