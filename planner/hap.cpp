#include "planner/hap.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace hapsim::planner {
namespace {

// bearings round the goal at which the robot had it in view (goalSeenRoundUnseen): 10° bins
constexpr int kBearingBins = 36;

// a rewire must shorten the branch by more than this (m), so float noise cannot flip parents
constexpr float kCostEpsilon = 1e-4f;
// samples closer than this to their nearest node cannot be steered (m)
constexpr double kMinSteer = 1e-6;
// an edge whose footprint strip comes within this many map cells of the operating area's edge
// may read the fence (bilinear samples reach one cell over)
constexpr double kAreaMarginCells = 1.5;
// a stall's bubble is centred this far beyond its own radius from the robot (m)
constexpr double kStallMarkMargin = 0.1;
// ... searched along the path in steps of this (m)
constexpr double kStallMarkStep = 0.05;
// the shortcut looks at most this many waypoints ahead (keeps it O(n) per tick)
constexpr std::size_t kMaxShortcutSpan = 16;
// corner cutting moves a corner at most this far along each adjacent segment (m)
constexpr double kCornerCut = 0.25;
// the robot may join the graph at up to this many nearby vertices
constexpr std::size_t kMaxEntryVertices = 8;
// the rewire-from-random backlog is capped at this multiple of the tree size
constexpr std::size_t kMaxRandomBacklogFactor = 2;

HapParams validated(const HapParams& p) {
  p.validate();
  return p;
}

bool isHard(const HapParams& p) { return p.hazard_mode == HazardMode::hard; }

// one sample per map cell for long edges (graph edges, shortcuts)
int cellSegments(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return static_cast<int>(std::ceil((b - a).norm() / map.resolution()));
}

}  // namespace

Hap::Hap(const HapParams& params)
    : params_(validated(params)),
      cost_(makeCostModel(params_)),
      tree_(params_.neighbor_radius),
      hazards_(std::max(params_.hazard_radius, params_.soft_hazard_radius)),
      graph_(params_.graph_edge_radius) {}

bool Hap::onNewGround(const Eigen::Vector2d& p) {
  const float r2 = static_cast<float>(params_.progress_new_ground * params_.progress_new_ground);
  const Eigen::Vector2f q = p.cast<float>();
  for (const Eigen::Vector2f& t : trail_)
    if ((t - q).squaredNorm() <= r2) return false;
  trail_.push_back(q);
  return true;
}

void Hap::reset() {
  trail_.clear();
  tree_.clear();
  hazards_.clear();
  graph_.clear();
  seen_.clear();
  candidates_.clear();
  visited_.clear();
  q_rand_.clear();
  q_root_.clear();
  q_rand_head_ = q_root_head_ = 0;
  subgoal_ = {};
  subgoal_node_ = {};
  global_path_.clear();
  goal_ = Eigen::Vector2d::Constant(std::nan(""));
  root_vertex_ = kNoVertex;
  no_frontier_ticks_ = 0;
  goal_bearings_ = 0;
  goal_unseen_ = false;
  subgoal_is_fallback_ = false;
  pts_.clear();  // checkStall reads the last path
  pts_z_.clear();
  stall_ticks_ = 0;
  stall_yaw_ = 0.0;
  stats_ = {};
}

// ---------------------------------------------------------------------------------------------
// tick

Plan Hap::tick(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
               const Budget& budget, Rng& rng) {
  if (!has_area_) return tickOn(map, pose, goal, budget, rng);
  const FencedMap view(map, &area_);
  if (!view.fencesAny()) return tickOn(map, pose, goal, budget, rng);  // the window lies inside
  // a dense copy: the tick samples its view many times, the FencedMap would add a call per read
  view.copyTo(fenced_);
  return tickOn(fenced_, pose, goal, budget, rng);
}

Plan Hap::tickOn(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
                 const Budget& budget, Rng& rng) {
  Plan plan;
  ++stats_.tick;
  stats_.iterations = stats_.nodes_added = stats_.rewires = stats_.edge_checks = 0;

  if (!(goal == goal_)) {  // a new goal: keep tree, graph and hazards, forget the decisions
    goal_ = goal;
    subgoal_ = {};
    subgoal_node_ = {};
    global_path_.clear();
    visited_.clear();
    no_frontier_ticks_ = 0;
    goal_bearings_ = 0;
    goal_unseen_ = false;
    subgoal_is_fallback_ = false;
    closest_ = progress_anchor_ = (pose.xy - goal).norm();
    no_progress_ticks_ = 0;
  }
  window_ = windowAround(pose.xy, params_.window_size);
  pruned_this_tick_ = false;
  // what ∇ (and the unseen-goal verdict) may read this tick: the window and its margin
  if (params_.frontier_seen_memory || params_.goal_island_radius > 0) {
    const Eigen::Vector2d margin = Eigen::Vector2d::Constant(params_.frontier_radius);
    seen_.mark(map, window_.lo - margin, window_.hi + margin);
  }

  const bool root_changed = followRobot(map, pose, plan);
  checkStall(pose, plan);

  if ((pose.xy - goal).norm() <= params_.goal_tolerance) {
    plan.status = PlanStatus::reached;
    subgoal_ = {};
    fillStats(plan);
    return plan;
  }

  const double to_goal = (pose.xy - goal).norm();
  closest_ = std::min(closest_, to_goal);
  if (to_goal < progress_anchor_ - params_.progress_min_distance || onNewGround(pose.xy)) {
    progress_anchor_ = std::min(progress_anchor_, to_goal);
    no_progress_ticks_ = 0;
  } else {
    ++no_progress_ticks_;
  }
  plan.closest_approach = closest_;
  if (to_goal >= params_.goal_island_view_min && to_goal <= params_.goal_island_radius) {
    const double a = std::atan2(pose.xy.y() - goal.y(), pose.xy.x() - goal.x());  // [-π, π]
    const int k =
        std::min(kBearingBins - 1, static_cast<int>((a + kPi) / (2 * kPi / kBearingBins)));
    goal_bearings_ |= std::uint64_t{1} << k;
  }

  grow(map, goal, budget, rng, plan);
  rewireRandom(map, budget.rewire_random);
  rewireRoot(map, budget.rewire_root);
  updateCandidates(map);
  updateGlobalFrontiers(map);
  decide(map, pose, goal, root_changed, plan);
  buildPath(map, pose, plan);
  fillStats(plan);
#ifndef NDEBUG
  const std::string broken = checkInvariants();
  assert(broken.empty() && "planner invariant broken; see checkInvariants()");
#endif
  return plan;
}

// ---------------------------------------------------------------------------------------------
// root and window (Alg. 1 lines 8-10)

bool Hap::followRobot(const MapView& map, const Pose2& pose, Plan& plan) {
  const Eigen::Vector2d r = pose.xy;
  auto newRoot = [&] {
    const NodeId root = tree_.addRoot(r.cast<float>());
    root_vertex_ = addGraphVertex(map, root, VertexKind::root);
  };
  if (tree_.empty()) {
    newRoot();
    return false;
  }
  const NodeId root = tree_.root();
  const double d_root = (r - tree_.pos(root)).norm();
  if (d_root <= params_.root_change_distance) return false;

  // the nearest node the robot can reach in a straight feasible line becomes the root
  near_.clear();
  tree_.index().forEachWithin(r, params_.neighbor_radius, [&](std::uint32_t id, double d2) {
    near_.push_back({static_cast<float>(d2), id});
  });
  std::sort(near_.begin(), near_.end());
  NodeId next = kNoNode;
  for (const auto& [d2, id] : near_) {
    if (id == root) break;  // the root itself is still the closest reachable node
    if (edgeOk(map, r, tree_.pos(id), true)) {
      next = id;
      break;
    }
  }
  if (next == kNoNode) {
    if (d_root <= 2.0 * params_.neighbor_radius) return false;
    // the robot left the tree (e.g. drove a graph path): start a new tree at the robot
    tree_.clear();
    q_rand_.clear();
    q_root_.clear();
    q_rand_head_ = q_root_head_ = 0;
    ++stats_.tree_resets;
    plan.events.push_back({PlanEventType::tree_reset, SubgoalKind::none, r, 0.0});
    newRoot();
    return true;
  }
  tree_.reroot(next);
  if (!(tree_.node(next).flags & Tree::kDisqualified)) disqualify(next);  // the robot is there
  // V_R: every root joins the graph, linked to the previous root the robot came from
  const VertexId old_root_vertex = root_vertex_;
  root_vertex_ = addGraphVertex(map, next, VertexKind::root);
  if (old_root_vertex != kNoVertex) linkVertices(map, old_root_vertex, root_vertex_, false);
  plan.events.push_back({PlanEventType::root_changed, SubgoalKind::none, tree_.pos(next), 0.0});
  if (params_.mode == Mode::hap) pruneOutsideWindow();
  compactCandidates();
  return true;
}

void Hap::pruneOutsideWindow() {
  const std::size_t before = tree_.size();
  const NodeId root = tree_.root();
  for (NodeId v = 0; v < tree_.idBound(); ++v) {
    if (!tree_.alive(v) || v == root) continue;
    if (!window_.contains(tree_.pos(v))) tree_.removeSubtree(v);  // subtree goes too (doc)
  }
  stats_.tree_nodes_pruned += before - tree_.size();
  pruned_this_tick_ = true;
}

// ---------------------------------------------------------------------------------------------
// growth (Alg. 1 lines 3-7)

bool Hap::edgeOk(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 bool from_root, EdgeCheck* out, int min_segments) {
  ++stats_.edge_checks;
  const EdgeCheck ec = checkEdge(map, a, b, params_, min_segments);
  if (out) *out = ec;
  if (!ec.ok()) return false;
  if (isHard(params_) && hazards_.blocksSegment(a, b, from_root)) return false;
  return true;
}

float Hap::penaltyAt(const Eigen::Vector2d& p) const {
  if (isHard(params_)) return 1.0f;
  const double d = hazards_.nearestCentre(p, params_.soft_hazard_radius);
  if (!std::isfinite(d)) return 1.0f;
  return static_cast<float>(
      (params_.soft_max_penalty - 1.0) / (1.0 + params_.soft_regression * std::exp(d)) + 1.0);
}

void Hap::grow(const MapView& map, const Eigen::Vector2d& goal, const Budget& budget, Rng& rng,
               Plan& plan) {
  const Box2 area = intersect(window_, Box2{map.minCorner(), map.maxCorner()});
  if (area.empty()) return;
  const bool goal_in = area.contains(goal);
  for (int it = 0; it < budget.iterations; ++it) {
    ++stats_.iterations;
    Eigen::Vector2d s;
    bool have = false;
    for (int r = 0; r <= params_.sample_retries && !have; ++r) {
      if (goal_in && rng.uniform() < params_.goal_bias)
        s = goal;
      else
        s = {rng.uniform(area.lo.x(), area.hi.x()), rng.uniform(area.lo.y(), area.hi.y())};
      have = !(isHard(params_) && hazards_.inside(s)) &&
             !tree_.index().anyWithin(s, params_.min_node_distance);
    }
    if (have) tryExtend(map, s, plan);
  }
}

bool Hap::tryExtend(const MapView& map, const Eigen::Vector2d& s, Plan& plan) {
  const NodeId n = tree_.index().nearest(s);
  const Eigen::Vector2d pn = tree_.pos(n);
  const double d = (s - pn).norm();
  if (d < kMinSteer) return false;
  const Eigen::Vector2d q =
      d > params_.step ? Eigen::Vector2d(pn + (s - pn) * (params_.step / d)) : s;

  // the new node itself: known ground, outside bubbles, not crowding another node
  const Eigen::Vector2i cell = map.cellOf(q);
  if (!map.known(cell.x(), cell.y())) return false;
  if (isHard(params_) && hazards_.inside(q)) return false;
  if (tree_.index().anyWithin(q, params_.min_node_distance)) return false;

  EdgeCheck ec;
  if (!edgeOk(map, pn, q, n == tree_.root(), &ec)) {
    if (ec.terrainFailure() && !nearAreaEdge(map, pn, q, params_.footprint_half_width))
      markFailure(n, q, plan);
    return false;
  }
  // the robot may turn on the spot at any node: what is sensed around it must allow that
  if (!nodeClear(map, q)) return false;

  // RRT* choose-parent: cheapest feasible neighbour, checked in cost order
  const float pen = penaltyAt(q);
  const Eigen::Vector2f qf = q.cast<float>();
  near_.clear();
  tree_.index().forEachWithin(q, params_.neighbor_radius, [&](std::uint32_t id, double) {
    if (id != n) near_.push_back({tree_.costVia(id, qf, pen), id});
  });
  std::sort(near_.begin(), near_.end());
  NodeId parent = n;
  float best = tree_.costVia(n, qf, pen);
  float edge_grad = static_cast<float>(ec.mean_slope);
  for (const auto& [c, id] : near_) {
    if (c + kCostEpsilon >= best) break;
    EdgeCheck e2;
    if (edgeOk(map, tree_.pos(id), q, id == tree_.root(), &e2)) {
      parent = id;
      edge_grad = static_cast<float>(e2.mean_slope);
      ++stats_.rewires;
      break;
    }
  }
  const NodeId v = tree_.addChild(parent, qf, edge_grad, pen);
  q_rand_.push_back(tree_.ref(v));
  ++stats_.nodes_added;
  return true;
}

bool Hap::nodeClear(const MapView& map, const Eigen::Vector2d& q) {
  // a placement rule, not a failed connection: it sets no sector bit (Eq. 5 counts directions
  // in which the terrain stops an edge; a disc that fails on a rock beside a node says nothing
  // about the directions out of its parent, and counting it ringed forest starts in bubbles)
  return checkTurnClearance(map, q, params_).ok();
}

bool Hap::nearAreaEdge(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       double reach) const {
  if (!has_area_) return false;
  // the samples lie within `reach` of the segment; bilinear reads reach one cell further
  const double m = reach + kAreaMarginCells * map.resolution();
  const Eigen::Vector2d mv = Eigen::Vector2d::Constant(m);
  const Box2 inner{area_.box.lo + mv, area_.box.hi - mv};
  return !inner.contains(a) || !inner.contains(b);
}

// ---------------------------------------------------------------------------------------------
// saturated nodes and hazards (Eq. 5, §IV-A)

void Hap::markFailure(NodeId n, const Eigen::Vector2d& toward, Plan& plan) {
  const Eigen::Vector2d dir = toward - tree_.pos(n);
  const int k = sectorIndex(std::atan2(dir.y(), dir.x()), params_.sector_rule);
  if (k < 0) return;
  TreeNode& node = tree_.mutableNode(n);
  if (!recordFailure(node.sectors, k, params_.saturation_sectors)) return;
  const NodeId root = tree_.root();
  if (n == root) return;  // the robot's own node never becomes a hazard
  if (params_.saturate_leaves_only && !tree_.isLeaf(n)) return;
  // a hard bubble over the robot would cut every edge out of the root: wait until it moved on
  if (isHard(params_) && (tree_.pos(n) - tree_.pos(root)).norm() < params_.hazard_radius) return;
  saturate(n, plan);
}

void Hap::saturate(NodeId n, Plan& plan) {
  // the code's soft hazard drops the node itself; a hard bubble cuts it with everything inside
  const Eigen::Vector2d p = tree_.pos(n);
  if (!isHard(params_)) tree_.removeSubtree(n);
  markHazard(p, plan);
}

void Hap::markHazard(const Eigen::Vector2d& p, Plan& plan) {
  const NodeId root = tree_.root();
  if (isHard(params_)) {
    const double r = params_.hazard_radius;
    hazards_.add(p, r);
    plan.events.push_back({PlanEventType::hazard_marked, SubgoalKind::none, p, r});
    // no node and no edge inside the bubble: remove them with their subtrees
    ids_.clear();
    tree_.index().forEachWithin(p, r + params_.neighbor_radius,
                                [&](std::uint32_t id, double) { ids_.push_back(id); });
    std::sort(ids_.begin(), ids_.end());
    for (NodeId v : ids_) {
      if (!tree_.alive(v) || v == root) continue;
      const Eigen::Vector2d pv = tree_.pos(v);
      bool cut = (pv - p).norm() < r;
      const NodeId par = tree_.node(v).parent;
      if (!cut && par != kNoNode) {
        const bool exempt = par == root && (tree_.pos(root) - p).norm() < r;
        cut = !exempt && pointSegmentDistance(p, pv, tree_.pos(par)) < r;
      }
      if (cut) tree_.removeSubtree(v);
    }
  } else {
    // the code's soft hazard: raise the penalty of nodes around it
    const double r = params_.soft_hazard_radius;
    hazards_.add(p, r);
    plan.events.push_back({PlanEventType::hazard_marked, SubgoalKind::none, p, r});
    ids_.clear();
    tree_.index().forEachWithin(p, r, [&](std::uint32_t id, double) { ids_.push_back(id); });
    for (NodeId v : ids_) {
      if (v == root) continue;
      const float pen = penaltyAt(tree_.pos(v));
      if (pen > tree_.node(v).penalty) tree_.setPenalty(v, pen);
    }
    tree_.recomputeCosts();
  }
}

void Hap::checkStall(const Pose2& pose, Plan& plan) {
  if (params_.stall_patience <= 0) return;
  // pts_ still holds the last tick's path, which starts where the robot then stood
  double length = 0.0;
  for (std::size_t i = 1; i < pts_.size(); ++i) length += (pts_[i] - pts_[i - 1]).norm();
  const bool driving = length > 2.0 * params_.stall_distance;
  // moving: the centre went stall_distance, or a turn on the spot swept the strip's sides as
  // far (a half turn takes seconds and is the follower at work, not a failed drive)
  const double turn = params_.footprint_half_width > 0.0
                          ? params_.stall_distance / params_.footprint_half_width
                          : std::numeric_limits<double>::infinity();
  if (!driving || (pose.xy - stall_anchor_).norm() > params_.stall_distance ||
      std::fabs(wrapAngle(pose.yaw - stall_yaw_)) > turn) {
    stall_anchor_ = pose.xy;
    stall_yaw_ = pose.yaw;
    stall_ticks_ = 0;
    return;
  }
  if (++stall_ticks_ < params_.stall_patience) return;
  stall_anchor_ = pose.xy;
  stall_yaw_ = pose.yaw;
  stall_ticks_ = 0;
  // the bubble's centre: the first point of the path a bubble's radius (plus a margin) from both
  // the robot and the root, which a bubble must never cover (it would cut every edge out of the
  // root); none on the path, no bubble
  const double want =
      (isHard(params_) ? params_.hazard_radius : params_.soft_hazard_radius) + kStallMarkMargin;
  const Eigen::Vector2d root = tree_.pos(tree_.root());
  auto clear = [&](const Eigen::Vector2d& q) {
    return (q - pose.xy).norm() >= want && (q - root).norm() >= want;
  };
  Eigen::Vector2d p;
  bool found = false;
  for (std::size_t i = 1; i < pts_.size() && !found; ++i) {
    const Eigen::Vector2d a = pts_[i - 1], b = pts_[i];
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / kStallMarkStep)));
    for (int k = 1; k <= n && !found; ++k) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / n);
      if (clear(q)) p = q, found = true;
    }
  }
  if (!found) return;
  markHazard(p, plan);
  subgoal_ = {};  // choose again, round the bubble
}

// ---------------------------------------------------------------------------------------------
// RT-RRT* rewiring

bool Hap::tryRewire(const MapView& map, NodeId x, NodeId v) {
  const NodeId root = tree_.root();
  if (v == x || v == root || !tree_.alive(v)) return false;
  const TreeNode& nv = tree_.node(v);
  if (nv.parent == x || tree_.node(x).parent == v) return false;
  const float c = tree_.costVia(x, tree_.posf(v), nv.penalty);
  if (c + kCostEpsilon >= nv.cost) return false;
  EdgeCheck ec;
  if (!edgeOk(map, tree_.pos(x), tree_.pos(v), x == root, &ec)) return false;
#ifndef NDEBUG
  // consistent costs already rule out x below v; make sure
  for (NodeId u = x; u != kNoNode; u = tree_.node(u).parent) assert(u != v);
#endif
  tree_.setParent(v, x, static_cast<float>(ec.mean_slope));
  ++stats_.rewires;
  return true;
}

void Hap::rewireRandom(const MapView& map, int budget) {
  for (int pops = 0; pops < budget && q_rand_head_ < q_rand_.size(); ++pops) {
    const NodeRef x = q_rand_[q_rand_head_++];
    if (!tree_.alive(x)) continue;
    ids_.clear();
    tree_.index().forEachWithin(tree_.pos(x.id), params_.neighbor_radius,
                                [&](std::uint32_t id, double) { ids_.push_back(id); });
    for (NodeId v : ids_)
      if (tryRewire(map, x.id, v)) q_rand_.push_back(tree_.ref(v));  // cascade, as RT-RRT*
  }
  // drop the consumed front; cap the backlog so a busy tree cannot grow the queue forever
  if (q_rand_head_ > 0 && 2 * q_rand_head_ >= q_rand_.size()) {
    q_rand_.erase(q_rand_.begin(), q_rand_.begin() + static_cast<std::ptrdiff_t>(q_rand_head_));
    q_rand_head_ = 0;
  }
  const std::size_t cap = kMaxRandomBacklogFactor * std::max<std::size_t>(tree_.size(), 64);
  if (q_rand_.size() - q_rand_head_ > cap) {
    q_rand_.erase(q_rand_.begin(),
                  q_rand_.end() - static_cast<std::ptrdiff_t>(cap));  // keep the newest
    q_rand_head_ = 0;
  }
}

void Hap::rewireRoot(const MapView& map, int budget) {
  if (tree_.empty()) return;
  bool restarted = false;
  for (int pops = 0; pops < budget; ++pops) {
    if (q_root_head_ >= q_root_.size()) {
      if (restarted) break;  // one full sweep per tick at most
      q_root_.clear();
      q_root_head_ = 0;
      ++sweep_;
      tree_.mutableNode(tree_.root()).stamp = sweep_;  // 16 bits: a wrap skips one re-queue
      q_root_.push_back(tree_.ref(tree_.root()));
      restarted = true;
    }
    const NodeRef x = q_root_[q_root_head_++];
    if (!tree_.alive(x)) continue;
    ids_.clear();
    tree_.index().forEachWithin(tree_.pos(x.id), params_.neighbor_radius,
                                [&](std::uint32_t id, double) { ids_.push_back(id); });
    for (NodeId v : ids_) {
      if (!tree_.alive(v)) continue;
      tryRewire(map, x.id, v);
      if (tree_.node(v).stamp != sweep_) {
        tree_.mutableNode(v).stamp = sweep_;
        q_root_.push_back(tree_.ref(v));
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// candidate target nodes (Eq. 6-7) and the history graph (§IV-B)

void Hap::disqualify(NodeId v) {
  TreeNode& n = tree_.mutableNode(v);
  if (n.flags & Tree::kCandidate) {
    for (Candidate& c : candidates_) {
      if (c.node.id != v || c.node.gen != n.gen) continue;
      if (c.vertex != kNoVertex) {
        GraphVertex& gv = graph_.mutableVertex(c.vertex);
        gv.flags = static_cast<std::uint8_t>(gv.flags & ~HistoryGraph::kFrontier);
      }
      c.node = {};  // compacted below
    }
  }
  n.flags = static_cast<std::uint8_t>((n.flags & ~Tree::kCandidate) | Tree::kDisqualified);
}

void Hap::updateCandidates(const MapView& map) {
  const NodeId root = tree_.root();
  for (NodeId v = 0; v < tree_.idBound(); ++v) {
    if (!tree_.alive(v) || v == root) continue;
    const TreeNode& n = tree_.node(v);
    if (n.flags & Tree::kDisqualified) continue;
    if (!tree_.isLeaf(v)) {  // "always a leaf": a child ends candidacy for good
      disqualify(v);
      continue;
    }
    const Eigen::Vector2d p = tree_.pos(v);
    if (!window_.contains(p)) continue;  // ∇ is only evaluated inside the window
    const double nabla = nablaAt(map, p);
    if (nabla > params_.frontier_known_max || besideDrop(map, p)) {
      disqualify(v);
      continue;
    }
    if (n.flags & Tree::kCandidate) {
      for (Candidate& c : candidates_) {
        if (c.node.id != v || c.node.gen != n.gen) continue;
        c.nabla_max = std::max(c.nabla_max, static_cast<float>(nabla));
        if (c.vertex != kNoVertex)
          graph_.mutableVertex(c.vertex).nabla_max =
              std::max(graph_.vertex(c.vertex).nabla_max, c.nabla_max);
      }
      continue;
    }
    tree_.mutableNode(v).flags |= Tree::kCandidate;
    Candidate c{tree_.ref(v), kNoVertex, static_cast<float>(nabla)};
    addBranchToGraph(map, v, c);
    candidates_.push_back(c);
  }
  compactCandidates();
}

void Hap::compactCandidates() {
  // forget entries whose node is gone or no longer a candidate; their vertices stay (S_G)
  candidates_.erase(std::remove_if(candidates_.begin(), candidates_.end(),
                                   [&](const Candidate& c) {
                                     return !tree_.alive(c.node) ||
                                            !(tree_.node(c.node.id).flags & Tree::kCandidate);
                                   }),
                    candidates_.end());
}

void Hap::updateGlobalFrontiers(const MapView& map) {
  for (VertexId v = 0; v < graph_.vertexCount(); ++v) {
    GraphVertex& gv = graph_.mutableVertex(v);
    if (!(gv.flags & HistoryGraph::kFrontier)) continue;
    const Eigen::Vector2d p = gv.p.cast<double>();
    if (!window_.contains(p)) continue;
    if (tree_.alive(gv.tree) && (tree_.node(gv.tree.id).flags & Tree::kCandidate)) continue;
    // back in the window without its tree node: keep it only while it still borders the unknown
    const double nabla = nablaAt(map, p);
    if (nabla > params_.frontier_known_max || (isHard(params_) && hazards_.inside(p)))
      gv.flags = static_cast<std::uint8_t>(gv.flags & ~HistoryGraph::kFrontier);
    else
      gv.nabla_max = std::max(gv.nabla_max, static_cast<float>(nabla));
  }
}

VertexId Hap::addGraphVertex(const MapView& map, NodeId n, VertexKind kind) {
  const Eigen::Vector2d p = tree_.pos(n);
  const VertexId near = graph_.nearestWithin(p, params_.graph_vertex_spacing);
  if (near != kNoVertex) return near;  // merged: the graph stays sparse
  const VertexId v = graph_.addVertex(p, static_cast<float>(map.heightAt(p)), kind, tree_.ref(n));
  connectVertex(map, v);
  return v;
}

void Hap::connectVertex(const MapView& map, VertexId v) {
  const Eigen::Vector2d pv = graph_.pos(v);
  verts_.clear();
  graph_.forEachWithin(pv, params_.graph_edge_radius, [&](std::uint32_t u, double) {
    if (u != v) verts_.push_back(u);
  });
  std::sort(verts_.begin(), verts_.end());
  for (VertexId u : verts_) {
    const Eigen::Vector2d pu = graph_.pos(u);
    // only while the map covers both ends can the edge be checked
    if (edgeOk(map, pu, pv, false, nullptr, cellSegments(map, pu, pv))) graph_.addEdge(u, v);
  }
}

void Hap::addBranchToGraph(const MapView& map, NodeId leaf, Candidate& cand) {
  // V_F (the candidate) and V_W (its branch back to the root, which is in V_R), linked in order
  tree_.branch(leaf, branch_);
  VertexId prev = kNoVertex;
  bool anchored = false;  // prev sits on a branch node, and skipped_ follow it along tree edges
  skipped_.clear();       // branch nodes merged into prev since
  for (std::size_t i = branch_.size(); i-- > 0;) {
    const NodeId u = branch_[i];
    const bool is_leaf = i + 1 == branch_.size();
    const std::size_t before = graph_.vertexCount();
    VertexId vtx = addGraphVertex(map, u, branchKind(u, is_leaf));
    bool exact = graph_.vertexCount() != before;  // a new vertex sits on the node
    if (is_leaf) {
      cand.vertex = vtx;
      GraphVertex& gv = graph_.mutableVertex(vtx);
      gv.flags =
          static_cast<std::uint8_t>((gv.flags | HistoryGraph::kFrontier) & ~HistoryGraph::kVisited);
      gv.nabla_max = std::max(gv.nabla_max, cand.nabla_max);
      gv.tree = tree_.ref(leaf);
    }
    if (vtx == prev) {  // merged into the vertex just made: the next link is not a tree edge
      skipped_.push_back(u);
      continue;
    }
    if (prev != kNoVertex) {
      linkVertices(map, prev, vtx, anchored && skipped_.empty() && exact);
      if (params_.graph_keeps_branch_links && anchored && !graph_.hasEdge(prev, vtx)) {
        // the straight link failed, but the tree edges from prev's node passed: the nodes since
        // get vertices of their own, linked by those edges, so the frontier stays reachable
        VertexId from = prev;
        for (NodeId s : skipped_) from = chainVertex(map, from, s, branchKind(s, false));
        if (exact)
          linkVertices(map, from, vtx, true);
        else
          vtx = chainVertex(map, from, u, branchKind(u, is_leaf));
        exact = true;
      }
    }
    prev = vtx;
    anchored = exact;
    skipped_.clear();
    if (!exact && !is_leaf) break;  // the rest of the branch joined the graph earlier
  }
}

VertexKind Hap::branchKind(NodeId u, bool is_leaf) const {
  return is_leaf ? VertexKind::frontier
                 : (u == tree_.root() ? VertexKind::root : VertexKind::waypoint);
}

VertexId Hap::chainVertex(const MapView& map, VertexId from, NodeId n, VertexKind kind) {
  // a vertex of its own on tree node n (no merge), linked to `from` by n's tree edge
  const Eigen::Vector2d p = tree_.pos(n);
  const VertexId v = graph_.addVertex(p, static_cast<float>(map.heightAt(p)), kind, tree_.ref(n));
  connectVertex(map, v);
  linkVertices(map, from, v, true);
  return v;
}

void Hap::linkVertices(const MapView& map, VertexId a, VertexId b, bool tree_edge) {
  if (a == b || graph_.hasEdge(a, b)) return;
  // both ends on consecutive tree nodes: the tree edge was checked when it was made
  const Eigen::Vector2d pa = graph_.pos(a), pb = graph_.pos(b);
  if (tree_edge || edgeOk(map, pa, pb, false, nullptr, cellSegments(map, pa, pb)))
    graph_.addEdge(a, b);
}

void Hap::entryVertices(const MapView& map, const Eigen::Vector2d& from) {
  // vertices the robot can drive to in a straight feasible line, with that distance as the
  // starting cost: an isolated one nearby must not hide the connected graph behind it
  near_.clear();
  entries_.clear();
  graph_.forEachWithin(from, params_.graph_edge_radius, [&](std::uint32_t v, double d2) {
    near_.push_back({static_cast<float>(d2), v});
  });
  std::sort(near_.begin(), near_.end());
  for (const auto& [d2, v] : near_) {
    if (entries_.size() >= kMaxEntryVertices) break;
    const Eigen::Vector2d pv = graph_.pos(v);
    if (d2 == 0.0f || edgeOk(map, from, pv, true, nullptr, cellSegments(map, from, pv)))
      entries_.push_back({std::sqrt(d2), v});
  }
}

bool Hap::globalPathTo(const MapView& map, VertexId target) {
  global_path_.clear();
  entryVertices(map, tree_.pos(tree_.root()));
  if (entries_.empty()) return false;
  graph_.shortestFromMany(entries_, dist_, prev_);
  if (!std::isfinite(dist_[target])) return false;
  for (VertexId v = target; v != kNoVertex; v = prev_[v]) global_path_.push_back(v);
  std::reverse(global_path_.begin(), global_path_.end());
  return true;
}

// ---------------------------------------------------------------------------------------------
// decision making (Alg. 2, Eq. 8-9)

bool Hap::nearVisited(const Eigen::Vector2d& p) const {
  const double r2 = params_.visited_radius * params_.visited_radius;
  for (const Eigen::Vector2f& v : visited_)
    if ((v.cast<double>() - p).squaredNorm() <= r2) return true;
  return false;
}

NodeId Hap::goalNode(const MapView&, const Eigen::Vector2d& goal) const {
  if (!window_.contains(goal) || tree_.empty()) return kNoNode;
  const NodeId n = tree_.index().nearest(goal);
  if (n == SpatialHash::kNone) return kNoNode;
  return (tree_.pos(n) - goal).norm() <= params_.goal_tolerance ? n : kNoNode;
}

LocalTerms Hap::localTerms(NodeId n, const Eigen::Vector2d& goal) {
  LocalTerms t;
  const TreeNode& node = tree_.node(n);
  t.length = node.cost;
  t.gradient = tree_.gradToRoot(n);
  t.dist_to_goal = (tree_.pos(n) - goal).norm();
  tree_.branch(n, branch_);
  for (std::size_t i = 1; i + 1 < branch_.size(); ++i) {  // Υ: turning between edges
    const Eigen::Vector2d a = tree_.pos(branch_[i]) - tree_.pos(branch_[i - 1]);
    const Eigen::Vector2d b = tree_.pos(branch_[i + 1]) - tree_.pos(branch_[i]);
    t.turning += std::fabs(wrapAngle(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x())));
  }
  return t;
}

bool Hap::subgoalValid(const MapView& map) {
  switch (subgoal_.kind) {
    case SubgoalKind::none:
      return false;
    case SubgoalKind::goal:
    case SubgoalKind::local:
      return tree_.alive(subgoal_node_) &&
             (params_.mode == Mode::full_tree || window_.contains(tree_.pos(subgoal_node_.id)));
    case SubgoalKind::global: {
      if (subgoal_.id >= graph_.vertexCount()) return false;
      const GraphVertex& gv = graph_.vertex(subgoal_.id);
      if (!(gv.flags & HistoryGraph::kFrontier)) return false;
      return globalPathTo(map, subgoal_.id);
    }
  }
  return false;
}

void Hap::fallbackLeaves(const MapView& map, const Eigen::Vector2d& goal) {
  ids_.clear();
  terms_.clear();
  const NodeId root = tree_.root();
  for (NodeId v = 0; v < tree_.idBound(); ++v) {
    if (!tree_.alive(v) || v == root || !tree_.isLeaf(v)) continue;
    const Eigen::Vector2d p = tree_.pos(v);
    if (!window_.contains(p) || nearVisited(p) || (isHard(params_) && hazards_.inside(p))) continue;
    if (nablaAt(map, p) > params_.fallback_known_max || besideDrop(map, p)) continue;
    ids_.push_back(v);
    terms_.push_back(localTerms(v, goal));
  }
}

void Hap::chooseSubgoal(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
                        Plan& plan) {
  (void)pose;
  const SubgoalKind old_kind = subgoal_.kind;
  const NodeRef old_node = subgoal_node_;
  subgoal_ = {};
  subgoal_node_ = {};
  global_path_.clear();

  // S_T: live candidates inside the window
  ids_.clear();
  terms_.clear();
  std::size_t local_all = 0;
  // the best Cost^G among S_T, for HapParams::few_local_by_global_cost
  double local_global_cost = std::numeric_limits<double>::infinity();
  for (const Candidate& c : candidates_) {
    if (!tree_.alive(c.node)) continue;
    const Eigen::Vector2d p = tree_.pos(c.node.id);
    if (!window_.contains(p)) continue;
    ++local_all;
    if (nearVisited(p)) continue;
    ids_.push_back(c.node.id);
    terms_.push_back(localTerms(c.node.id, goal));
    local_global_cost =
        std::min(local_global_cost, cost_->global({(p - goal).norm(), c.nabla_max, 0.0}));
  }
  stats_.local_candidates = local_all;
  // HapParams::keep_explored_subgoal: the local subgoal being driven to, no longer a candidate
  // now that its circle is known, stays a choice for pickLocal (whose hysteresis keeps it). It
  // is not a frontier: n_δ and Cost^G below count the live candidates only, so a dead end's
  // last leaf still sends the decision global.
  const std::size_t live_local = ids_.size();
  if (params_.keep_explored_subgoal && old_kind == SubgoalKind::local && tree_.alive(old_node) &&
      std::find(ids_.begin(), ids_.end(), old_node.id) == ids_.end()) {
    const Eigen::Vector2d p = tree_.pos(old_node.id);
    if (window_.contains(p) && !nearVisited(p)) {
      ids_.push_back(old_node.id);
      terms_.push_back(localTerms(old_node.id, goal));
    }
  }

  auto pickLocal = [&] {
    cost_->local(terms_, costs_);
    std::size_t best = 0;
    for (std::size_t i = 1; i < costs_.size(); ++i)
      if (costs_[i] < costs_[best]) best = i;  // ties: the older candidate
    // hysteresis: keep the previous local subgoal unless the best beats it by the margin
    if (old_kind == SubgoalKind::local && tree_.alive(old_node)) {
      for (std::size_t i = 0; i < ids_.size(); ++i)
        if (ids_[i] == old_node.id && costs_[i] <= costs_[best] + params_.subgoal_switch_margin)
          best = i;
    }
    subgoal_ = {SubgoalKind::local, tree_.pos(ids_[best]), costs_[best], ids_[best]};
    subgoal_node_ = tree_.ref(ids_[best]);
  };

  // S_G: frontier vertices outside the window, reachable on the graph
  std::size_t global_all = 0;
  if (!use_graph_) {
    if (!ids_.empty()) pickLocal();
  } else if (live_local < static_cast<std::size_t>(params_.min_local_candidates)) {
    entryVertices(map, tree_.pos(tree_.root()));
    const bool joined = !entries_.empty();
    if (joined) graph_.shortestFromMany(entries_, dist_, prev_);
    VertexId best = kNoVertex;
    double best_cost = std::numeric_limits<double>::infinity();
    for (VertexId v = 0; v < graph_.vertexCount(); ++v) {
      const GraphVertex& gv = graph_.vertex(v);
      if (!(gv.flags & HistoryGraph::kFrontier) || (gv.flags & HistoryGraph::kVisited)) continue;
      const Eigen::Vector2d p = gv.p.cast<double>();
      if (window_.contains(p)) continue;
      ++global_all;
      if (!joined || !std::isfinite(dist_[v]) || nearVisited(p)) continue;
      const double c = cost_->global({(p - goal).norm(), gv.nabla_max, dist_[v]});
      if (c < best_cost) best_cost = c, best = v;  // ties: the lower id
    }
    // HapParams::few_local_by_global_cost: a local candidate Cost^G ranks above every global
    // one stays the subgoal
    if (params_.few_local_by_global_cost && local_global_cost < best_cost) {
      pickLocal();
    } else if (best != kNoVertex) {
      subgoal_ = {SubgoalKind::global, graph_.pos(best), best_cost, best};
      for (VertexId v = best; v != kNoVertex; v = prev_[v]) global_path_.push_back(v);
      std::reverse(global_path_.begin(), global_path_.end());
    } else if (!ids_.empty()) {
      pickLocal();  // fewer than n_δ local candidates but nothing global: use them
    }
  } else {
    pickLocal();
  }
  stats_.global_candidates = global_all;

  // the last resort (HapParams::fallback_known_max), once the planner waited half its patience
  // for a candidate, and while the robot drives to one it chose
  const bool was_fallback = subgoal_is_fallback_;
  subgoal_is_fallback_ = false;
  if (subgoal_.kind == SubgoalKind::none &&
      params_.fallback_known_max > params_.frontier_known_max &&
      (was_fallback || 2 * no_frontier_ticks_ >= params_.no_frontier_patience)) {
    fallbackLeaves(map, goal);
    if (!ids_.empty()) {
      pickLocal();
      subgoal_is_fallback_ = true;
    }
  }

  const bool same = subgoal_.kind == old_kind && subgoal_.kind == SubgoalKind::local &&
                    subgoal_node_.id == old_node.id && subgoal_node_.gen == old_node.gen;
  if (subgoal_.kind != SubgoalKind::none && !same) {
    plan.events.push_back(
        {PlanEventType::subgoal_chosen, subgoal_.kind, subgoal_.xy, subgoal_.cost});
    if (subgoal_.kind != old_kind)
      plan.events.push_back({PlanEventType::mode_switch, subgoal_.kind, subgoal_.xy, 0.0});
  }
}

void Hap::decide(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
                 bool root_changed, Plan& plan) {
  if (isHard(params_) && hazards_.inside(goal)) {
    if (plan.status != PlanStatus::unreachable && subgoal_.kind != SubgoalKind::none)
      plan.events.push_back({PlanEventType::unreachable, SubgoalKind::none, goal, 0.0});
    subgoal_ = {};
    plan.status = PlanStatus::unreachable;
    plan.unreachable = UnreachableReason::goal_in_hazard;
    return;
  }
  // "S+ found": head straight for the goal once the tree reaches it
  const NodeId gnode = goalNode(map, goal);
  if (gnode != kNoNode) {
    if (subgoal_.kind != SubgoalKind::goal) {
      plan.events.push_back({PlanEventType::subgoal_chosen, SubgoalKind::goal, goal, 0.0});
      plan.events.push_back({PlanEventType::mode_switch, SubgoalKind::goal, goal, 0.0});
    }
    subgoal_ = {SubgoalKind::goal, goal, 0.0, gnode};
    subgoal_node_ = tree_.ref(gnode);
    plan.status = PlanStatus::navigating;
    no_frontier_ticks_ = 0;
    checkProgressBudget(goal, plan);
    return;
  }
  if (subgoal_.kind == SubgoalKind::goal) subgoal_ = {};  // the goal node went away
  if (goalSeenRoundUnseen(map, goal)) {
    if (!goal_unseen_)
      plan.events.push_back({PlanEventType::unreachable, SubgoalKind::none, goal, closest_});
    goal_unseen_ = true;
    subgoal_ = {};
    plan.status = PlanStatus::unreachable;
    plan.unreachable = UnreachableReason::goal_unseen;
    return;
  }

  // arrived: at the subgoal, or at the end its path was cut back to (trimPathEnd): as close as
  // the body may go
  const bool at_trimmed = subgoal_.kind != SubgoalKind::none && trimmed_for_ == subgoal_.xy &&
                          (pose.xy - trimmed_end_).norm() <= params_.subgoal_tolerance;
  const bool arrived = subgoal_.kind != SubgoalKind::none &&
                       ((pose.xy - subgoal_.xy).norm() <= params_.subgoal_tolerance || at_trimmed);
  if (arrived) {
    visited_.push_back(subgoal_.xy.cast<float>());
    plan.events.push_back({PlanEventType::subgoal_reached, subgoal_.kind, subgoal_.xy, 0.0});
    if (subgoal_.kind == SubgoalKind::global) {
      GraphVertex& gv = graph_.mutableVertex(subgoal_.id);
      gv.flags =
          static_cast<std::uint8_t>((gv.flags | HistoryGraph::kVisited) & ~HistoryGraph::kFrontier);
    }
  }
  const bool valid = !arrived && subgoalValid(map);
  const bool redecide = !valid || (params_.decide_on == DecideOn::root_change && root_changed &&
                                   subgoal_.kind == SubgoalKind::local);
  if (redecide) chooseSubgoal(map, pose, goal, plan);

  if (subgoal_.kind == SubgoalKind::none) {
    ++no_frontier_ticks_;
    if (no_frontier_ticks_ >= params_.no_frontier_patience) {
      if (no_frontier_ticks_ == params_.no_frontier_patience)
        plan.events.push_back({PlanEventType::unreachable, SubgoalKind::none, goal, 0.0});
      plan.status = PlanStatus::unreachable;
      plan.unreachable = UnreachableReason::no_frontier;
    } else {
      plan.status = PlanStatus::no_frontier;
    }
  } else {
    no_frontier_ticks_ = 0;
    plan.status = PlanStatus::navigating;
  }
  checkProgressBudget(goal, plan);
}

bool Hap::goalSeenRoundUnseen(const MapView& map, const Eigen::Vector2d& goal) {
  // HAP grows its tree only onto seen ground, so where the robot has had the goal in view from
  // every side (no 90° arc round it without a pose) and its ground is still unseen, walled in by
  // seen ground, no frontier leads there: a pit's floor in the shadow of its walls, the inside of a
  // ring wall. Unseen ground that reaches past goal_island_radius may hide a way in (a ramp seen
  // from nowhere yet), and a goal in view from one side only may be in a shadow that another side
  // shows.
  if (params_.goal_island_radius <= 0 || goal_bearings_ == 0) return false;
  int gap = 0, longest = 0;  // the longest run of bins without a pose, round the circle
  for (int k = 0; k < 2 * kBearingBins; ++k) {
    gap = (goal_bearings_ >> (k % kBearingBins)) & 1u ? 0 : gap + 1;
    longest = std::max(longest, gap);
  }
  if (longest >= kBearingBins / 4) return false;  // a 90° arc round the goal never stood on
  const Eigen::Vector2i g = map.cellOf(goal);
  auto seenCell = [&](int ix, int iy) { return map.known(ix, iy) || seen_.seen(map, ix, iy); };
  if (seenCell(g.x(), g.y())) return false;
  // an 8-connected flood over unseen cells from the goal's, in the square of half size n round
  // it; the operating area's outside is a wall
  const int n = static_cast<int>(std::ceil(params_.goal_island_radius / map.resolution()));
  const int side = 2 * n + 1;
  const double r2 = params_.goal_island_radius * params_.goal_island_radius;
  flood_seen_.assign(static_cast<std::size_t>(side) * side, 0);
  flood_stack_.clear();
  flood_stack_.push_back(n * side + n);
  flood_seen_[static_cast<std::size_t>(n) * side + n] = 1;
  while (!flood_stack_.empty()) {
    const int c = flood_stack_.back();
    flood_stack_.pop_back();
    const int cx = c % side, cy = c / side;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= side || y >= side) continue;
        const std::size_t i = static_cast<std::size_t>(y) * side + x;
        if (flood_seen_[i]) continue;
        flood_seen_[i] = 1;
        const int ix = g.x() + x - n, iy = g.y() + y - n;
        if (seenCell(ix, iy)) continue;
        const Eigen::Vector2d p = map.cellCenter(ix, iy);
        if (has_area_ && !area_.box.contains(p)) continue;
        if ((p - goal).squaredNorm() > r2) return false;  // the unseen ground reaches out
        flood_stack_.push_back(y * side + x);
      }
    }
  }
  return true;
}

void Hap::checkProgressBudget(const Eigen::Vector2d& goal, Plan& plan) {
  // a budget for progress: frontiers that never lead closer (a rim, a ramp below a wall) must not
  // be explored until the time limit, nor a goal whose path is cut back short of it (trimPathEnd:
  // the goal at the rim of ground the robot cannot see) waited for
  if (params_.progress_patience > 0 && plan.status != PlanStatus::unreachable &&
      no_progress_ticks_ >= params_.progress_patience) {
    if (no_progress_ticks_ == params_.progress_patience)
      plan.events.push_back({PlanEventType::unreachable, SubgoalKind::none, goal, closest_});
    subgoal_ = {};
    plan.status = PlanStatus::unreachable;
    plan.unreachable = UnreachableReason::no_progress;
  }
}

// ---------------------------------------------------------------------------------------------
// path (tree branch or graph + branch), shortcut and smoothing

void Hap::buildPath(const MapView& map, const Pose2& pose, Plan& plan) {
  plan.subgoal = subgoal_;
  plan.global = subgoal_.kind == SubgoalKind::global;
  pts_.clear();
  pts_z_.clear();
  if (subgoal_.kind == SubgoalKind::none || plan.status != PlanStatus::navigating) return;
  pts_.push_back(pose.xy);
  pts_z_.push_back(map.heightAt(pose.xy));
  if (subgoal_.kind == SubgoalKind::global) {
    const NodeId root = tree_.root();
    pts_.push_back(tree_.pos(root));
    pts_z_.push_back(map.heightAt(tree_.pos(root)));
    for (VertexId v : global_path_) {
      pts_.push_back(graph_.pos(v));
      pts_z_.push_back(graph_.vertex(v).z);
    }
  } else {
    // the branch from the root: the robot-root leg is kept unless the shortcut proves the robot
    // can skip it, so the unchecked first leg never grazes what the tree edges avoid
    tree_.branch(subgoal_node_.id, branch_);
    for (std::size_t i = 0; i < branch_.size(); ++i) {
      pts_.push_back(tree_.pos(branch_[i]));
      pts_z_.push_back(map.heightAt(tree_.pos(branch_[i])));
    }
    if (subgoal_.kind == SubgoalKind::goal) appendGoalLeg(map);
  }
  shortcutAndSmooth(map);
  trimPathEnd(map);
  plan.path.resize(pts_.size());
  for (std::size_t i = 0; i < pts_.size(); ++i)
    plan.path[i] = Eigen::Vector3d(pts_[i].x(), pts_[i].y(), pts_z_[i]);
}

void Hap::appendGoalLeg(const MapView& map) {
  const Eigen::Vector2d from = pts_.back(), goal = subgoal_.xy;
  Eigen::Vector2d end = goal;
  if (!edgeOk(map, from, goal, false)) {
    // the leg to the goal itself fails (a goal on a crest: the strip round it touches the unseen
    // ground beyond); a leg that stops half the tolerance short of the goal still lets the
    // robot arrive, with its wheels on the checked leg (trimPathEnd keeps such an end)
    const double half = 0.5 * params_.goal_tolerance, d = (goal - from).norm();
    if (!params_.goal_end_untrimmed || d <= half) return;
    end = goal + (from - goal) * (half / d);
    if ((end - from).norm() < kMinSteer || !edgeOk(map, from, end, false)) return;
  }
  pts_.push_back(end);
  pts_z_.push_back(map.heightAt(end));
}

void Hap::trimPathEnd(const MapView& map) {
  if (params_.node_clearance_ahead <= 0.0 || pts_.size() < 2) return;
  // the robot stops at the path's end with half its body ahead of it, in the heading of the last
  // leg: move the end back along that leg until the strip ahead of it is known and feasible (a
  // frontier leaf or the goal may lie right at a rim); a leg with no such point is dropped
  const std::size_t untrimmed = pts_.size();
  trimmed_for_ = Eigen::Vector2d::Constant(std::nan(""));
  // a path that ends within half the goal's tolerance is never driven to its end: the robot
  // reaches the goal with its centre at least half the tolerance short of the end, over the
  // path's checked legs. The end itself may lie where the ground ahead is unseen (a goal on a
  // crest); backed off from there, it would fall outside the tolerance and the robot would stop
  // short of the goal for good
  if (params_.goal_end_untrimmed && subgoal_.kind == SubgoalKind::goal &&
      (pts_.back() - subgoal_.xy).norm() <= 0.5 * params_.goal_tolerance)
    return;
  while (pts_.size() >= 2) {
    const Eigen::Vector2d a = pts_[pts_.size() - 2], b = pts_.back();
    const double len = (b - a).norm();
    if (len < kMinSteer) {
      pts_.pop_back();
      pts_z_.pop_back();
      continue;
    }
    const Eigen::Vector2d d = (b - a) / len;
    for (double back = 0.0; back < len; back += map.resolution()) {
      const Eigen::Vector2d e = b - d * back;
      if (clearAheadOfEnd(map, e, d, params_)) {
        if (back > 0.0 || pts_.size() < untrimmed) {
          trimmed_end_ = e;
          trimmed_for_ = subgoal_.xy;
        }
        pts_.back() = e;
        pts_z_.back() = map.heightAt(e);
        return;
      }
    }
    if (pts_.size() == 2) {  // not even the robot's own spot: stand still
      pts_.pop_back();
      pts_z_.pop_back();
      trimmed_end_ = pts_.front();
      trimmed_for_ = subgoal_.xy;
      return;
    }
    pts_.pop_back();
    pts_z_.pop_back();
  }
}

void Hap::shortcutAndSmooth(const MapView& map) {
  auto straightOk = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, bool from_robot) {
    return edgeOk(map, a, b, from_robot, nullptr, cellSegments(map, a, b));
  };
  if (params_.shortcut_path && pts_.size() > 2) {
    std::vector<Eigen::Vector2d> out{pts_.front()};
    std::vector<double> out_z{pts_z_.front()};
    std::size_t i = 0;
    while (i + 1 < pts_.size()) {
      std::size_t j = std::min(pts_.size() - 1, i + kMaxShortcutSpan);
      while (j > i + 1 && !straightOk(pts_[i], pts_[j], i == 0)) --j;
      out.push_back(pts_[j]);
      out_z.push_back(pts_z_[j]);
      i = j;
    }
    pts_.swap(out);
    pts_z_.swap(out_z);
  }
  for (int pass = 0; pass < params_.smooth_passes && pts_.size() > 2; ++pass) {
    std::vector<Eigen::Vector2d> out{pts_.front()};
    std::vector<double> out_z{pts_z_.front()};
    for (std::size_t k = 1; k + 1 < pts_.size(); ++k) {
      const Eigen::Vector2d a = out.back(), b = pts_[k], c = pts_[k + 1];
      const double lab = (a - b).norm(), lcb = (c - b).norm();
      const Eigen::Vector2d q1 = b + (a - b) * std::min(0.25, kCornerCut / std::max(lab, 1e-9));
      const Eigen::Vector2d q2 = b + (c - b) * std::min(0.25, kCornerCut / std::max(lcb, 1e-9));
      if (straightOk(a, q1, out.size() == 1) && straightOk(q1, q2, false) &&
          straightOk(q2, c, false)) {
        out.push_back(q1);
        out_z.push_back(map.heightAt(q1));
        out.push_back(q2);
        out_z.push_back(map.heightAt(q2));
      } else {
        out.push_back(b);
        out_z.push_back(pts_z_[k]);
      }
    }
    out.push_back(pts_.back());
    out_z.push_back(pts_z_.back());
    pts_.swap(out);
    pts_z_.swap(out_z);
  }
}

// ---------------------------------------------------------------------------------------------
// stats, memory, invariants

std::size_t Hap::bytes() const {
  return tree_.bytes() + graph_.bytes() + hazards_.bytes() + stats_.other_bytes;
}

void Hap::fillStats(Plan& plan) {
  stats_.tree_nodes = tree_.size();
  stats_.tree_nodes_created = tree_.created();
  stats_.graph_vertices = graph_.vertexCount();
  stats_.graph_edges = graph_.edgeCount();
  stats_.hazards = hazards_.size();
  stats_.tree_bytes = tree_.bytes();
  stats_.graph_bytes = graph_.bytes();
  stats_.hazard_bytes = hazards_.bytes();
  stats_.other_bytes =
      candidates_.capacity() * sizeof(Candidate) + visited_.capacity() * sizeof(Eigen::Vector2f) +
      trail_.capacity() * sizeof(Eigen::Vector2f) + flood_seen_.capacity() +
      flood_stack_.capacity() * sizeof(std::int32_t) +
      (q_rand_.capacity() + q_root_.capacity()) * sizeof(NodeRef) +
      (ids_.capacity() + branch_.capacity() + skipped_.capacity()) * sizeof(NodeId) +
      near_.capacity() * sizeof(std::pair<float, NodeId>) + terms_.capacity() * sizeof(LocalTerms) +
      costs_.capacity() * sizeof(double) + dist_.capacity() * sizeof(float) +
      (prev_.capacity() + global_path_.capacity() + verts_.capacity()) * sizeof(VertexId) +
      entries_.capacity() * sizeof(std::pair<float, VertexId>) +
      pts_.capacity() * sizeof(Eigen::Vector2d) + pts_z_.capacity() * sizeof(double) +
      seen_.bytes();
  stats_.bytes = stats_.tree_bytes + stats_.graph_bytes + stats_.hazard_bytes + stats_.other_bytes;
  plan.stats = stats_;
}

std::string Hap::checkInvariants() const {
  std::string err = tree_.checkInvariants();
  if (!err.empty()) return "tree: " + err;
  const NodeId root = tree_.root();
  for (NodeId v = 0; v < tree_.idBound(); ++v) {
    if (!tree_.alive(v)) continue;
    const Eigen::Vector2d p = tree_.pos(v);
    if (isHard(params_) && v != root && hazards_.inside(p))
      return "node " + std::to_string(v) + " inside a hazard bubble";
    if (pruned_this_tick_ && params_.mode == Mode::hap && !window_.contains(p))
      return "node " + std::to_string(v) + " outside the window after a prune";
    const TreeNode& n = tree_.node(v);
    if ((n.flags & Tree::kCandidate) && !tree_.isLeaf(v))
      return "candidate " + std::to_string(v) + " is not a leaf";
    if ((n.flags & Tree::kCandidate) && (n.flags & Tree::kDisqualified))
      return "candidate " + std::to_string(v) + " is also disqualified";
  }
  for (const Candidate& c : candidates_)
    if (!tree_.alive(c.node)) return "stale candidate entry";
  return "";
}

const char* toString(UnreachableReason r) {
  switch (r) {
    case UnreachableReason::none:
      return "none";
    case UnreachableReason::goal_in_hazard:
      return "goal_in_hazard";
    case UnreachableReason::no_frontier:
      return "no_frontier";
    case UnreachableReason::no_progress:
      return "no_progress";
    case UnreachableReason::goal_unseen:
      return "goal_unseen";
  }
  return "none";
}

}  // namespace hapsim::planner
