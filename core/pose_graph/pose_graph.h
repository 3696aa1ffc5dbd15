#pragma once
// Multi-session pose-graph optimisation (paper Sec. III-B, "Multi-session Factor Graph
// Optimization"): all sessions' vertices, odometry, loop and inter-session edges, solved with
// Ceres Levenberg–Marquardt, a Cauchy loss on the chosen edge kinds, constant vertices held
// fixed. The residual is documented in core/pose_graph/se3_residual.h.

#include <compare>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/session/session.h"

namespace exomap::core {

// A vertex of the merged graph: the session's index in the merge and the vertex id in it.
struct VertexKey {
  int session = 0;
  int64_t id = 0;
  auto operator<=>(const VertexKey&) const = default;
};

// How to optimise. Defaults suit a merge of a few sessions of a few hundred vertices.
struct PoseGraphOptions {
  int max_iterations = 100;
  double function_tolerance = 1e-6;  // relative cost change that stops the solver
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  double max_time_seconds = 60.0;    // wall-clock budget of one Optimize call
  int num_threads = 1;               // 1 or 2 (the daemon shares two cores)
  double cauchy_scale = 3.0;         // residual norm (sigmas) where Cauchy bends; inliers ~√6
  bool robust_odometry = false;      // Cauchy loss on kOdometry edges
  bool robust_loop = true;           // Cauchy loss on kLoop edges
  bool robust_inter_session = true;  // Cauchy loss on kInterSession edges

  // Returns true when usable; otherwise false with the reason in *error.
  bool IsValid(std::string* error) const;
};

// How far the optimisation moved one session's vertices from their poses before the call.
struct SessionDisplacement {
  int session = 0;
  double max_translation = 0;  // metres, largest over the session's vertices
  double max_rotation = 0;     // radians, largest over the session's vertices
  int64_t worst_vertex = 0;    // id of the vertex with the largest translation
  double path_length = 0;      // metres along the vertices in id order, before the call
  // What is left of the move once the best rigid motion of the whole session is taken out
  // (least squares over the vertex positions, Eigen::umeyama): a rigid re-anchoring leaves
  // 0 here, a bent or torn session does not. 0 for sessions of fewer than 3 vertices.
  double max_deformation = 0;           // metres
  double max_deformation_rotation = 0;  // radians
  int64_t worst_deformed_vertex = 0;
};

// How an Optimize call ended: Ceres' ceres::TerminationType, plus kNotRun before any call.
// The graph installs no iteration callbacks, so the two kUser* values do not occur today;
// they are listed so every Ceres outcome has a name.
enum class PoseGraphTermination {
  kNotRun,         // no Optimize call produced this result
  kConvergence,    // a tolerance was met (also: no edges, nothing to optimise)
  kNoConvergence,  // max_iterations or the time limit ran out; the poses are usable
  kFailure,        // the solver failed; the poses are left unchanged
  kUserSuccess,    // an iteration callback ended the solve, successfully
  kUserFailure,    // an iteration callback ended the solve, unsuccessfully
};

// "not_run", "convergence", "no_convergence", "failure", "user_success", "user_failure".
const char* PoseGraphTerminationName(PoseGraphTermination termination);

// What one Optimize call did.
struct PoseGraphResult {
  double initial_cost = 0;  // Ceres cost ½Σρ(‖r‖²) before and after
  double final_cost = 0;
  int iterations = 0;
  PoseGraphTermination termination = PoseGraphTermination::kNotRun;
  std::string message;      // Ceres' own explanation
  double time_seconds = 0;
  int num_vertices = 0;
  int num_edges = 0;
  int num_constant_vertices = 0;
  // Vertices fixed automatically because their connected part of the graph had no
  // constant vertex (one per such part, its smallest key), so the problem stays regular.
  std::vector<VertexKey> auto_anchored;
  std::vector<SessionDisplacement> displacement;  // one per session, ascending index
};

// A merged pose graph: add vertices and edges, hold some constant, optimise, read poses.
class PoseGraph {
 public:
  // Adds one vertex with its initial pose in the map frame; kAlreadyExists on a repeated key,
  // kInvalidArgument on a non-finite pose or a zero quaternion (others are normalised).
  Status AddVertex(const VertexKey& key, const Pose& T_map_vertex);

  // Adds a session's vertices, each mapped into the map frame as T_map_session · T_m_b.
  Status AddSession(int session, const std::vector<Vertex>& vertices,
                    const Pose& T_map_session = Pose());

  // Adds a constraint T_from_to between two known vertices; kNotFound for an unknown one,
  // kInvalidArgument for a self-loop, a non-finite pose or information that is not
  // symmetric positive definite.
  Status AddEdge(const VertexKey& from, const VertexKey& to, const Pose& T_from_to,
                 const Matrix6d& information, EdgeKind kind);

  // Adds a session's own edges (odometry and loop), both ends in `session`.
  Status AddSessionEdges(int session, const std::vector<Edge>& edges);

  // Holds one vertex constant during optimisation; kNotFound when unknown.
  Status SetConstant(const VertexKey& key);

  // Holds every vertex of a session constant; kNotFound when the session has none.
  Status SetSessionConstant(int session);

  // Replaces the current pose of every listed vertex that exists (a warm start from a
  // previous solution); returns how many were replaced. Unknown keys are ignored.
  int SetPoses(const std::map<VertexKey, Pose>& poses);

  // Re-initialises every free vertex that has edges from the edges alone (chordal rotation
  // relaxation, then linear translations; Carlone et al., ICRA 2015), keeping constant
  // vertices (and each unanchored part's smallest key) as they are. For graphs whose
  // initial poses are far off (heavy drift); not robust to wrong edges, so use it before
  // outlier edges are added or when there are none. kFailedPrecondition if singular.
  Status InitializeChordal();

  // Optimises in place. On a solver failure or a non-finite result the poses are restored
  // to what they were before the call and a kFailedPrecondition status explains why.
  StatusOr<PoseGraphResult> Optimize(const PoseGraphOptions& options);

  // The current pose of a vertex; kNotFound when unknown.
  StatusOr<Pose> GetPose(const VertexKey& key) const;

  // Every vertex's current pose.
  std::map<VertexKey, Pose> Poses() const;

  // A session's vertices with their current poses (ids as added, ascending), timestamp 0.
  std::vector<Vertex> SessionVertices(int session) const;

  int num_vertices() const { return static_cast<int>(nodes_.size()); }
  int num_edges() const { return static_cast<int>(edges_.size()); }

 private:
  struct Node {
    VertexKey key;
    double t[3];
    double q[4];  // Eigen order x, y, z, w
    bool constant = false;
  };
  struct EdgeEntry {
    int from;
    int to;
    Pose measured;
    Matrix6d sqrt_information;
    EdgeKind kind;
  };

  std::vector<VertexKey> FindGaugeFreeParts() const;
  std::vector<bool> HeldFixed() const;
  std::vector<SessionDisplacement> Displacements(const std::vector<Node>& before) const;
  static Pose PoseOf(const Node& node);

  std::vector<Node> nodes_;
  std::map<VertexKey, int> index_;
  std::vector<EdgeEntry> edges_;
};

}  // namespace exomap::core
