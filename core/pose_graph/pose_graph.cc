#include "core/pose_graph/pose_graph.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>

#include "core/common/union_find.h"
#include "core/pose_graph/se3_residual.h"

namespace exomap::core {
namespace {

std::string KeyName(const VertexKey& key) {
  return "vertex " + std::to_string(key.id) + " of session " + std::to_string(key.session);
}

bool IsFinitePose(const Pose& pose) {
  return pose.translation.allFinite() && pose.rotation.coeffs().allFinite();
}

// One vertex before and after an optimisation.
struct VertexMove {
  int64_t id = 0;
  Pose before, after;
};

// How a session's vertices (in id order) moved: the largest move, the path length before,
// and the largest move left after the best rigid fit of before -> after positions.
SessionDisplacement DisplacementOf(int session, const std::vector<VertexMove>& moves) {
  SessionDisplacement d;
  d.session = session;
  const int n = static_cast<int>(moves.size());
  Eigen::Matrix3Xd from(3, n), to(3, n);
  for (int i = 0; i < n; ++i) {
    const VertexMove& m = moves[i];
    from.col(i) = m.before.translation;
    to.col(i) = m.after.translation;
    const double moved = (to.col(i) - from.col(i)).norm();
    if (i == 0 || moved > d.max_translation) {
      d.max_translation = moved;
      d.worst_vertex = m.id;
    }
    d.max_rotation = std::max(d.max_rotation, m.after.rotation.angularDistance(m.before.rotation));
    if (i > 0) d.path_length += (from.col(i) - from.col(i - 1)).norm();
  }
  if (n < 3) return d;
  const Eigen::Matrix4d fit = Eigen::umeyama(from, to, /*with_scaling=*/false);
  if (!fit.allFinite()) return d;
  const Eigen::Matrix3d R = fit.topLeftCorner<3, 3>();
  const Eigen::Quaterniond q_fit(R);
  for (int i = 0; i < n; ++i) {
    const double left = (to.col(i) - (R * from.col(i) + fit.topRightCorner<3, 1>())).norm();
    if (i == 0 || left > d.max_deformation) {
      d.max_deformation = left;
      d.worst_deformed_vertex = moves[i].id;
    }
    d.max_deformation_rotation =
        std::max(d.max_deformation_rotation,
                 moves[i].after.rotation.angularDistance(q_fit * moves[i].before.rotation));
  }
  return d;
}

PoseGraphTermination FromCeres(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE: return PoseGraphTermination::kConvergence;
    case ceres::NO_CONVERGENCE: return PoseGraphTermination::kNoConvergence;
    case ceres::FAILURE: return PoseGraphTermination::kFailure;
    case ceres::USER_SUCCESS: return PoseGraphTermination::kUserSuccess;
    case ceres::USER_FAILURE: return PoseGraphTermination::kUserFailure;
  }
  return PoseGraphTermination::kFailure;
}

bool UsesRobustLoss(const PoseGraphOptions& options, EdgeKind kind) {
  switch (kind) {
    case EdgeKind::kOdometry:
      return options.robust_odometry;
    case EdgeKind::kLoop:
      return options.robust_loop;
    case EdgeKind::kInterSession:
      return options.robust_inter_session;
  }
  return false;
}

ceres::Solver::Options SolverOptions(const PoseGraphOptions& options) {
  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.max_solver_time_in_seconds = options.max_time_seconds;
  solver.num_threads = options.num_threads;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  return solver;
}

}  // namespace

const char* PoseGraphTerminationName(PoseGraphTermination termination) {
  switch (termination) {
    case PoseGraphTermination::kNotRun: return "not_run";
    case PoseGraphTermination::kConvergence: return "convergence";
    case PoseGraphTermination::kNoConvergence: return "no_convergence";
    case PoseGraphTermination::kFailure: return "failure";
    case PoseGraphTermination::kUserSuccess: return "user_success";
    case PoseGraphTermination::kUserFailure: return "user_failure";
  }
  return "unknown";
}

bool PoseGraphOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (!(function_tolerance >= 0) || !(gradient_tolerance >= 0) || !(parameter_tolerance >= 0)) {
    return fail("tolerances must be non-negative numbers");
  }
  if (!(max_time_seconds > 0)) return fail("max_time_seconds must be positive");
  if (num_threads < 1 || num_threads > 2) return fail("num_threads must be 1 or 2");
  if (!(cauchy_scale > 0) || !std::isfinite(cauchy_scale)) {
    return fail("cauchy_scale must be a positive number");
  }
  return true;
}

Status PoseGraph::AddVertex(const VertexKey& key, const Pose& T_map_vertex) {
  if (index_.count(key) != 0) return AlreadyExists(KeyName(key) + " was added twice");
  const double norm = T_map_vertex.rotation.norm();
  if (!IsFinitePose(T_map_vertex) || norm < 1e-12) {
    return InvalidArgument(KeyName(key) + " has a non-finite pose or a zero quaternion");
  }
  Node node;
  node.key = key;
  // Unit quaternions are kept bit for bit (a fixed session must come back unchanged).
  const Eigen::Quaterniond q =
      std::abs(norm - 1.0) > 1e-12 ? T_map_vertex.rotation.normalized() : T_map_vertex.rotation;
  for (int i = 0; i < 3; ++i) node.t[i] = T_map_vertex.translation[i];
  for (int i = 0; i < 4; ++i) node.q[i] = q.coeffs()[i];
  index_[key] = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  return Status::Ok();
}

Status PoseGraph::AddSession(int session, const std::vector<Vertex>& vertices,
                             const Pose& T_map_session) {
  if (!IsFinitePose(T_map_session) || T_map_session.rotation.norm() < 1e-12) {
    return InvalidArgument("session " + std::to_string(session) +
                           " has a non-finite initial alignment");
  }
  const Eigen::Isometry3d T_map_session_iso = T_map_session.ToIsometry();
  const bool identity = T_map_session == Pose();
  for (const Vertex& vertex : vertices) {
    if (!IsFinitePose(vertex.T_m_b) || vertex.T_m_b.rotation.norm() < 1e-12) {
      return InvalidArgument(KeyName({session, vertex.id}) +
                             " has a non-finite pose or a zero quaternion");
    }
    const Pose pose =
        identity ? vertex.T_m_b : Pose::FromIsometry(T_map_session_iso * vertex.T_m_b.ToIsometry());
    EXOMAP_RETURN_IF_ERROR(AddVertex({session, vertex.id}, pose));
  }
  return Status::Ok();
}

Status PoseGraph::AddEdge(const VertexKey& from, const VertexKey& to, const Pose& T_from_to,
                          const Matrix6d& information, EdgeKind kind) {
  const std::string name =
      std::string(EdgeKindName(kind)) + " edge from " + KeyName(from) + " to " + KeyName(to);
  auto a = index_.find(from);
  auto b = index_.find(to);
  if (a == index_.end() || b == index_.end()) {
    return NotFound(name + " refers to an unknown vertex");
  }
  if (from == to) return InvalidArgument(name + " connects a vertex to itself");
  if (!IsFinitePose(T_from_to) || T_from_to.rotation.norm() < 1e-12 || !information.allFinite()) {
    return InvalidArgument(name + " has a non-finite pose, zero quaternion or information");
  }
  const double scale = std::max(1.0, information.cwiseAbs().maxCoeff());
  if ((information - information.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    return InvalidArgument(name + " has a non-symmetric information matrix");
  }
  Eigen::LLT<Matrix6d> llt(information);
  if (llt.info() != Eigen::Success) {
    return InvalidArgument(name + " has an information matrix that is not positive definite");
  }
  EdgeEntry edge{a->second, b->second, T_from_to, llt.matrixU(), kind};
  edge.measured.rotation.normalize();
  edges_.push_back(edge);
  return Status::Ok();
}

Status PoseGraph::AddSessionEdges(int session, const std::vector<Edge>& edges) {
  for (const Edge& edge : edges) {
    EXOMAP_RETURN_IF_ERROR(AddEdge({session, edge.from}, {session, edge.to}, edge.T_from_to,
                                   edge.information, edge.kind));
  }
  return Status::Ok();
}

Status PoseGraph::SetConstant(const VertexKey& key) {
  auto it = index_.find(key);
  if (it == index_.end()) return NotFound(KeyName(key) + " is unknown");
  nodes_[it->second].constant = true;
  return Status::Ok();
}

Status PoseGraph::SetSessionConstant(int session) {
  int count = 0;
  for (Node& node : nodes_) {
    if (node.key.session == session) {
      node.constant = true;
      ++count;
    }
  }
  if (count == 0) return NotFound("session " + std::to_string(session) + " has no vertices");
  return Status::Ok();
}

int PoseGraph::SetPoses(const std::map<VertexKey, Pose>& poses) {
  int replaced = 0;
  for (const auto& [key, pose] : poses) {
    auto it = index_.find(key);
    if (it == index_.end() || !IsFinitePose(pose) || pose.rotation.norm() < 1e-12) continue;
    Node& node = nodes_[it->second];
    // Unit quaternions are kept bit for bit, as in AddVertex: a session held constant must
    // come back with exactly the poses it went in with (settled layers compare them).
    const double norm = pose.rotation.norm();
    const Eigen::Quaterniond q =
        std::abs(norm - 1.0) > 1e-12 ? pose.rotation.normalized() : pose.rotation;
    for (int i = 0; i < 3; ++i) node.t[i] = pose.translation[i];
    for (int i = 0; i < 4; ++i) node.q[i] = q.coeffs()[i];
    ++replaced;
  }
  return replaced;
}

std::vector<VertexKey> PoseGraph::FindGaugeFreeParts() const {
  const int n = static_cast<int>(nodes_.size());
  UnionFind parts(n);
  std::vector<bool> has_edge(n, false);
  for (const EdgeEntry& edge : edges_) {
    parts.Unite(edge.from, edge.to);
    has_edge[edge.from] = has_edge[edge.to] = true;
  }
  std::vector<bool> anchored(n, false);
  for (int i = 0; i < n; ++i) {
    if (nodes_[i].constant) anchored[parts.Find(i)] = true;
  }
  // Smallest key per unanchored part (index_ iterates keys in ascending order).
  std::vector<VertexKey> result;
  for (const auto& [key, i] : index_) {
    const int root = parts.Find(i);
    if (!has_edge[i] || anchored[root]) continue;
    anchored[root] = true;
    result.push_back(key);
  }
  return result;
}

std::vector<SessionDisplacement> PoseGraph::Displacements(const std::vector<Node>& before) const {
  std::map<int, std::vector<size_t>> by_session;  // node indices, in ascending vertex id
  for (const auto& [key, i] : index_) by_session[key.session].push_back(i);
  std::vector<SessionDisplacement> result;
  for (const auto& [session, nodes] : by_session) {
    std::vector<VertexMove> moves;
    for (size_t i : nodes) {
      moves.push_back({nodes_[i].key.id, PoseOf(before[i]), PoseOf(nodes_[i])});
    }
    result.push_back(DisplacementOf(session, moves));
  }
  return result;
}

StatusOr<PoseGraphResult> PoseGraph::Optimize(const PoseGraphOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgument("pose-graph options: " + why);
  PoseGraphResult result;
  result.num_vertices = num_vertices();
  result.num_edges = num_edges();
  result.auto_anchored = FindGaugeFreeParts();
  std::vector<bool> fixed(nodes_.size(), false);
  for (const VertexKey& key : result.auto_anchored) fixed[index_.at(key)] = true;
  const std::vector<Node> before = nodes_;
  try {
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    ceres::EigenQuaternionManifold quaternion_manifold;
    ceres::CauchyLoss cauchy(options.cauchy_scale);
    std::vector<bool> in_problem(nodes_.size(), false);
    for (const EdgeEntry& edge : edges_) {
      auto* cost = new ceres::AutoDiffCostFunction<internal::Se3EdgeResidual, 6, 3, 4, 3, 4>(
          new internal::Se3EdgeResidual(edge.measured, edge.sqrt_information));
      Node& a = nodes_[edge.from];
      Node& b = nodes_[edge.to];
      problem.AddResidualBlock(cost, UsesRobustLoss(options, edge.kind) ? &cauchy : nullptr, a.t,
                               a.q, b.t, b.q);
      in_problem[edge.from] = in_problem[edge.to] = true;
    }
    for (size_t i = 0; i < nodes_.size(); ++i) {
      if (!in_problem[i]) continue;
      problem.SetManifold(nodes_[i].q, &quaternion_manifold);
      if (nodes_[i].constant || fixed[i]) {
        problem.SetParameterBlockConstant(nodes_[i].t);
        problem.SetParameterBlockConstant(nodes_[i].q);
        ++result.num_constant_vertices;
      }
    }
    if (edges_.empty()) {
      result.termination = PoseGraphTermination::kConvergence;
      result.message = "no edges: nothing to optimise";
      result.displacement = Displacements(before);
      return result;
    }
    ceres::Solver::Summary summary;
    ceres::Solve(SolverOptions(options), &problem, &summary);
    result.initial_cost = summary.initial_cost;
    result.final_cost = summary.final_cost;
    result.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
    result.termination = FromCeres(summary.termination_type);
    result.message = summary.message;
    result.time_seconds = summary.total_time_in_seconds;
    bool finite = std::isfinite(summary.final_cost);
    for (const Node& node : nodes_) {
      finite = finite && Eigen::Map<const Eigen::Vector3d>(node.t).allFinite() &&
               Eigen::Map<const Eigen::Vector4d>(node.q).allFinite();
    }
    if (!summary.IsSolutionUsable() || !finite) {
      nodes_ = before;
      return FailedPrecondition("pose-graph optimisation failed (" +
                                std::string(PoseGraphTerminationName(result.termination)) +
                                "): " + summary.message + "; poses left unchanged");
    }
  } catch (const std::exception& e) {
    nodes_ = before;
    return Internal(std::string("pose-graph optimisation threw: ") + e.what());
  }
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (!nodes_[i].constant && !fixed[i]) Eigen::Map<Eigen::Quaterniond>(nodes_[i].q).normalize();
  }
  result.displacement = Displacements(before);
  return result;
}

StatusOr<Pose> PoseGraph::GetPose(const VertexKey& key) const {
  auto it = index_.find(key);
  if (it == index_.end()) return NotFound(KeyName(key) + " is unknown");
  return PoseOf(nodes_[it->second]);
}

Pose PoseGraph::PoseOf(const Node& node) {
  Pose pose;
  pose.translation = Eigen::Map<const Eigen::Vector3d>(node.t);
  pose.rotation = Eigen::Map<const Eigen::Quaterniond>(node.q);
  return pose;
}

std::map<VertexKey, Pose> PoseGraph::Poses() const {
  std::map<VertexKey, Pose> poses;
  for (const auto& [key, i] : index_) poses[key] = *GetPose(key);
  return poses;
}

std::vector<Vertex> PoseGraph::SessionVertices(int session) const {
  std::vector<Vertex> vertices;
  for (auto it = index_.lower_bound({session, INT64_MIN});
       it != index_.end() && it->first.session == session; ++it) {
    Vertex vertex;
    vertex.id = it->first.id;
    vertex.T_m_b = *GetPose(it->first);
    vertices.push_back(vertex);
  }
  return vertices;
}

}  // namespace exomap::core
