#pragma once
// planner::Hap: the History-Aware Planner (ICRA 2024) and its Full Tree baseline.
//
// One tick(): follow the robot with the root (re-root + window prune), grow the HD-RRT within the
// window under an iteration budget (Alg. 1: sample, steer, feasibility, saturation + hazard
// bubbles, RRT* choose-parent, RT-RRT* rewiring), refresh candidate target nodes (Eq. 6-7) and the
// history graph, decide a subgoal (Alg. 2, Eq. 8-9) and return a smoothed path to it.
// Deterministic: the same map, poses, goals, budgets and seeded Rng give the same plans.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/map_view.h"
#include "core/rng.h"
#include "planner/costs.h"
#include "planner/feasibility.h"
#include "planner/geometry.h"
#include "planner/graph.h"
#include "planner/hazards.h"
#include "planner/operating_area.h"
#include "planner/params.h"
#include "planner/tree.h"

namespace hapsim::planner {

/// Overall outcome of a tick.
enum class PlanStatus : std::uint8_t {
  navigating,   ///< a subgoal is chosen and the path leads to it
  reached,      ///< the robot is within goal_tolerance of the goal
  no_frontier,  ///< no subgoal right now (tree still growing or nothing left); path is empty
  unreachable,  ///< the planner gave up on the goal (Plan::unreachable says why)
};

/// Why the planner gave up on the goal.
enum class UnreachableReason : std::uint8_t {
  none,
  goal_in_hazard,  ///< the goal lies in a hazard bubble
  no_frontier,     ///< no subgoal for no_frontier_patience ticks: nothing the tree reaches is left
  no_progress,     ///< the closest approach did not shrink for progress_patience ticks
  goal_unseen,     ///< the goal lies in unseen ground walled in and seen round from every side
};
const char* toString(UnreachableReason r);

/// What the current subgoal is.
enum class SubgoalKind : std::uint8_t { none, local, global, goal };

/// The subgoal the path leads to.
struct Subgoal {
  SubgoalKind kind = SubgoalKind::none;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  ///< position (m)
  double cost = 0.0;                             ///< its Cost^T or Cost^G (goal: 0)
  std::uint32_t id = 0xFFFFFFFFu;  ///< tree node (local, goal) or graph vertex (global)
};

/// Things the runner may log (events.jsonl).
enum class PlanEventType : std::uint8_t {
  subgoal_chosen,   ///< kind, position, value = cost
  mode_switch,      ///< kind = new kind (local <-> global <-> goal)
  hazard_marked,    ///< position = saturated node, value = bubble radius
  subgoal_reached,  ///< position
  root_changed,     ///< position = new root
  tree_reset,       ///< the robot left the tree: a new root at the robot
  unreachable,      ///< the planner gave up on the goal
};

struct PlanEvent {
  PlanEventType type = PlanEventType::subgoal_chosen;
  SubgoalKind kind = SubgoalKind::none;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double value = 0.0;
};

/// Counters after a tick. Sizes are live counts; bytes are heap bytes (capacity x element size
/// of every container the planner holds, nested ones included).
struct PlanStats {
  std::uint64_t tick = 0;
  std::size_t tree_nodes = 0;            ///< live tree nodes
  std::uint64_t tree_nodes_created = 0;  ///< nodes ever created
  std::uint64_t tree_nodes_pruned = 0;   ///< nodes removed by the window prune, ever
  std::size_t graph_vertices = 0;
  std::size_t graph_edges = 0;
  std::size_t hazards = 0;
  std::size_t local_candidates = 0;   ///< |S_T| (before the visited filter)
  std::size_t global_candidates = 0;  ///< |S_G| (before the visited filter)
  std::size_t bytes = 0;              ///< everything below together
  std::size_t tree_bytes = 0;
  std::size_t graph_bytes = 0;
  std::size_t hazard_bytes = 0;
  std::size_t other_bytes = 0;  ///< candidates, queues, visited, scratch
  // this tick only
  int iterations = 0;  ///< sampling iterations run
  int nodes_added = 0;
  int rewires = 0;                ///< parent changes by choose-parent or either rewire queue
  int edge_checks = 0;            ///< checkEdge calls
  std::uint64_t tree_resets = 0;  ///< ever
};

/// Result of one tick.
struct Plan {
  PlanStatus status = PlanStatus::no_frontier;
  UnreachableReason unreachable = UnreachableReason::none;  ///< set with status unreachable
  double closest_approach = 0.0;  ///< the robot's closest approach to this goal so far (m)
  /// Waypoints from the robot to the subgoal: x, y (m) and ground z (m, NaN where unknown).
  std::vector<Eigen::Vector3d> path;
  Subgoal subgoal;
  /// True when the path runs on the history graph (a global subgoal).
  bool global = false;
  std::vector<PlanEvent> events;
  PlanStats stats;
};

/// A live local candidate target node.
struct Candidate {
  NodeRef node;
  VertexId vertex = kNoVertex;  ///< its frontier vertex in the graph
  float nabla_max = 0.0f;
};

class Hap {
 public:
  /// Validates `params` (throws std::invalid_argument with a one-line message).
  explicit Hap(const HapParams& params);

  /// One planning step; see the file comment.
  Plan tick(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
            const Budget& budget, Rng& rng);

  /// The operating area (a mission's fence, planner/operating_area.h): a tick whose map reaches
  /// beyond it plans on its own dense copy of the map fenced to it (FencedMap), so no edge, node
  /// or frontier lies outside it. An edge whose footprint strip reaches within 1.5 map cells of
  /// the area's edge is judged on that view, but its failure counts toward no sector: the fence
  /// is not terrain, and counting it saturated the nodes along the fence into hazard bubbles over
  /// drivable ground. Default: none (the map as given). Kept by reset().
  void setOperatingArea(const OperatingArea& area) {
    area_ = area;
    has_area_ = true;
  }
  /// The operating area, or null when none was set.
  const OperatingArea* operatingArea() const { return has_area_ ? &area_ : nullptr; }

  /// Ablation switch: off, decisions never use the history graph (no global subgoals; fewer
  /// than n_δ local candidates are used as they are). Default on. Kept by reset().
  void setHistoryGraph(bool on) { use_graph_ = on; }

  /// Replaces the subgoal cost model (default: from params.cost_model).
  void setCostModel(std::unique_ptr<CostModel> model) { cost_ = std::move(model); }
  /// Forgets the tree, graph, hazards and decisions (a new run).
  void reset();

  const HapParams& params() const { return params_; }
  const Tree& tree() const { return tree_; }
  const HistoryGraph& graph() const { return graph_; }
  const HazardSet& hazards() const { return hazards_; }
  const std::vector<Candidate>& candidates() const { return candidates_; }
  /// The window of the last tick (m).
  const Box2& window() const { return window_; }
  const Subgoal& subgoal() const { return subgoal_; }
  /// Stats as of the last tick.
  const PlanStats& stats() const { return stats_; }
  /// Planner heap bytes right now.
  std::size_t bytes() const;

  /// Tree invariants plus the planner's own (no live node inside a bubble in hard mode, after a
  /// prune every node inside the window, candidates are live leaves). "" when all hold.
  std::string checkInvariants() const;

 private:
  // tick() on `map`, the view it plans on (the given map fenced to the operating area)
  Plan tickOn(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
              const Budget& budget, Rng& rng);
  // tree upkeep
  bool followRobot(const MapView& map, const Pose2& pose, Plan& plan);
  void pruneOutsideWindow();
  void grow(const MapView& map, const Eigen::Vector2d& goal, const Budget& budget, Rng& rng,
            Plan& plan);
  bool tryExtend(const MapView& map, const Eigen::Vector2d& sample, Plan& plan);
  // the turn-clearance disc at a new node q (feasibility.h)
  bool nodeClear(const MapView& map, const Eigen::Vector2d& q);
  // true when samples within `reach` of segment a-b may read the fence
  bool nearAreaEdge(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    double reach) const;
  void markFailure(NodeId n, const Eigen::Vector2d& toward, Plan& plan);
  void saturate(NodeId n, Plan& plan);
  void rewireRandom(const MapView& map, int budget);
  void rewireRoot(const MapView& map, int budget);
  bool tryRewire(const MapView& map, NodeId x, NodeId v);
  float penaltyAt(const Eigen::Vector2d& p) const;
  bool edgeOk(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
              bool from_root, EdgeCheck* out = nullptr, int min_segments = 0);
  // candidates and graph
  void updateCandidates(const MapView& map);
  void updateGlobalFrontiers(const MapView& map);
  VertexId addGraphVertex(const MapView& map, NodeId n, VertexKind kind);
  void addBranchToGraph(const MapView& map, NodeId leaf, Candidate& cand);
  // goal mode: the leg from the branch's end to the goal, or to half the tolerance short of it
  void appendGoalLeg(const MapView& map);
  VertexKind branchKind(NodeId u, bool is_leaf) const;
  VertexId chainVertex(const MapView& map, VertexId from, NodeId n, VertexKind kind);
  void connectVertex(const MapView& map, VertexId v);
  void linkVertices(const MapView& map, VertexId a, VertexId b, bool tree_edge);
  void entryVertices(const MapView& map, const Eigen::Vector2d& from);
  bool globalPathTo(const MapView& map, VertexId target);
  // decisions and paths
  bool nearVisited(const Eigen::Vector2d& p) const;
  // the mask ∇ reads beside the map, none when HapParams::frontier_seen_memory is off
  const SeenMask* seenMask() const { return params_.frontier_seen_memory ? &seen_ : nullptr; }
  // ∇ at p (Eq. 6) as the params read it: the seen mask, readable ground only
  double nablaAt(const MapView& map, const Eigen::Vector2d& p) const {
    return knownFraction(map, p, params_.frontier_radius, seenMask(), params_.frontier_readable);
  }
  // HapParams::frontier_skip_drops
  bool besideDrop(const MapView& map, const Eigen::Vector2d& p) const {
    return params_.frontier_skip_drops &&
           dropWithin(map, p, params_.frontier_radius, params_.slope_max);
  }
  void decide(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal, bool root_changed,
              Plan& plan);
  // true when the goal lies on ground never seen, walled in by seen ground within
  // goal_island_radius, and no 90° arc round it is without a pose in view of it (goal_island_*)
  bool goalSeenRoundUnseen(const MapView& map, const Eigen::Vector2d& goal);
  // ends the run unreachable once progress_patience ticks passed without progress
  void checkProgressBudget(const Eigen::Vector2d& goal, Plan& plan);
  // a robot that stood still for stall_patience ticks with a path to drive: a hazard ahead
  void checkStall(const Pose2& pose, Plan& plan);
  // a hazard bubble at p: hard, no node or edge inside it; soft, penalties around it
  void markHazard(const Eigen::Vector2d& p, Plan& plan);
  bool subgoalValid(const MapView& map);
  LocalTerms localTerms(NodeId n, const Eigen::Vector2d& goal);
  void disqualify(NodeId v);
  void compactCandidates();
  // true (and remembered) when p is farther than progress_new_ground from the trail
  bool onNewGround(const Eigen::Vector2d& p);
  // moves the path's end back until the body fits ahead of it (HapParams::node_clearance_ahead)
  void trimPathEnd(const MapView& map);
  void shortcutAndSmooth(const MapView& map);
  void chooseSubgoal(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
                     Plan& plan);
  // HapParams::fallback_known_max: the leaves that still border unseen ground into ids_/terms_
  void fallbackLeaves(const MapView& map, const Eigen::Vector2d& goal);
  NodeId goalNode(const MapView& map, const Eigen::Vector2d& goal) const;
  void buildPath(const MapView& map, const Pose2& pose, Plan& plan);
  void fillStats(Plan& plan);

  HapParams params_;
  std::unique_ptr<CostModel> cost_;
  Tree tree_;
  HazardSet hazards_;
  HistoryGraph graph_;
  SeenMask seen_;  // HapParams::frontier_seen_memory
  std::vector<Candidate> candidates_;
  std::vector<Eigen::Vector2f> visited_;
  std::vector<NodeRef> q_rand_, q_root_;
  std::size_t q_rand_head_ = 0, q_root_head_ = 0;
  std::uint16_t sweep_ = 0;
  Box2 window_;
  OperatingArea area_;  // setOperatingArea; has_area_ false: none
  bool has_area_ = false;
  // the tick's view: the map fenced to area_ (the planner's input, not counted in bytes())
  GridMap fenced_{1, 1, 1.0, {0, 0}};
  bool use_graph_ = true;  // setHistoryGraph
  bool pruned_this_tick_ = false;

  Subgoal subgoal_;
  NodeRef subgoal_node_;
  Eigen::Vector2d goal_ = Eigen::Vector2d::Constant(std::nan(""));
  VertexId root_vertex_ = kNoVertex;
  int no_frontier_ticks_ = 0;
  bool subgoal_is_fallback_ = false;       // the local subgoal came from fallbackLeaves
  Eigen::Vector2d trimmed_end_{0.0, 0.0};  // where trimPathEnd cut the last path back to ...
  Eigen::Vector2d trimmed_for_{std::nan(""), std::nan("")};  // ... for the subgoal here
  double closest_ = 0.0;                                     // closest approach to the goal (m)
  double progress_anchor_ = 0.0;  // distance to the goal at the last progress (m)
  int no_progress_ticks_ = 0;     // ticks since the last progress
  Eigen::Vector2d stall_anchor_ = Eigen::Vector2d::Zero();  // where the robot stood (checkStall)
  double stall_yaw_ = 0.0;                                  // ... heading that way (rad)
  int stall_ticks_ = 0;                                     // ... for this many ticks
  std::vector<Eigen::Vector2f> trail_;  // where the robot has been, progress_new_ground apart
  std::uint64_t goal_bearings_ = 0;     // bit k: a pose in view of the goal at bearing bin k
  bool goal_unseen_ = false;            // goalSeenRoundUnseen fired for this goal
  PlanStats stats_;

  // scratch reused between ticks (counted in bytes())
  std::vector<NodeId> ids_;
  std::vector<NodeId> branch_;
  std::vector<NodeId> skipped_;  // addBranchToGraph: branch nodes merged into the vertex before
  std::vector<std::pair<float, NodeId>> near_;
  std::vector<LocalTerms> terms_;
  std::vector<double> costs_;
  std::vector<float> dist_;
  std::vector<VertexId> prev_;
  std::vector<VertexId> global_path_;
  std::vector<std::pair<float, VertexId>> entries_;
  std::vector<VertexId> verts_;
  std::vector<Eigen::Vector2d> pts_;
  std::vector<std::uint8_t> flood_seen_;   // goalSeenRoundUnseen's flood: visited cells
  std::vector<std::int32_t> flood_stack_;  // ... and its stack
  std::vector<double> pts_z_;
};

}  // namespace hapsim::planner
