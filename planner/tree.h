#pragma once
// planner::Tree: the HD-RRT's storage. Plain nodes in one vector addressed by 32-bit ids; parents
// and children are ids; removed ids go to a free list and bump a generation, so a NodeRef held
// across a prune can tell that its node is gone. Map-dependent logic lives in Hap.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "planner/geometry.h"
#include "planner/spatial_hash.h"

namespace hapsim::planner {

using NodeId = std::uint32_t;
inline constexpr NodeId kNoNode = 0xFFFFFFFFu;

/// A node id plus the generation it had when the reference was taken.
struct NodeRef {
  NodeId id = kNoNode;
  std::uint16_t gen = 0;
};

/// One tree node (32 bytes; its position lives once, in the tree's spatial index: Tree::posf()).
/// Costs are kept consistent: cost = parent.cost + |p - parent.p| * penalty for every node but
/// the root (0). Γ (the summed gradability) is summed along the branch when a candidate is judged,
/// and heights are read from the map when needed, so neither is stored.
struct TreeNode {
  float cost = 0.0f;       ///< T: penalty-weighted branch length from the root (m)
  float edge_grad = 0.0f;  ///< mean gradability of the edge to the parent (ratio)
  float penalty = 1.0f;    ///< soft-hazard factor on the edge to the parent (1 = none)
  NodeId parent = kNoNode;
  NodeId first_child = kNoNode;
  NodeId next_sibling = kNoNode;
  std::uint16_t stamp = 0;   ///< last root-rewire sweep that queued this node (wraps)
  std::uint16_t gen = 0;     ///< bumped each time the slot is freed
  std::uint8_t sectors = 0;  ///< Eq. 5 saturated vector V: bit k = a failed connection in sector k
  std::uint8_t flags = 0;    ///< kAlive | kCandidate | kDisqualified
};

static_assert(sizeof(TreeNode) == 32, "TreeNode grew: update its comment and docs/planner.md");

class Tree {
 public:
  static constexpr std::uint8_t kAlive = 1, kCandidate = 2, kDisqualified = 4;

  /// `index_cell`: spatial index cell (m), about the neighbour radius.
  explicit Tree(double index_cell = 1.0);

  /// Drops every node (ids are freed, generations bumped).
  void clear();
  /// Creates the root at p (the tree must be empty).
  NodeId addRoot(const Eigen::Vector2f& p);
  /// Adds a leaf under `parent`; its costs follow from the parent.
  NodeId addChild(NodeId parent, const Eigen::Vector2f& p, float edge_grad, float penalty);
  /// Moves v (not the root) under new_parent and updates the costs of v's subtree. new_parent
  /// must not lie in v's subtree.
  void setParent(NodeId v, NodeId new_parent, float edge_grad);
  /// Removes v and its whole subtree; appends the removed ids to `removed` if given.
  void removeSubtree(NodeId v, std::vector<NodeId>* removed = nullptr);
  /// Makes v the root by reversing the parent chain from v to the old root, then recomputes
  /// every cost from the new root.
  void reroot(NodeId v);
  /// Recomputes every node's cost from the root (after penalties change).
  void recomputeCosts();
  /// Sets a node's soft-hazard penalty (call recomputeCosts() after a batch).
  void setPenalty(NodeId v, float penalty) { nodes_[v].penalty = penalty; }

  NodeId root() const { return root_; }
  bool empty() const { return root_ == kNoNode; }
  bool alive(NodeId v) const { return v < nodes_.size() && (nodes_[v].flags & kAlive); }
  bool alive(const NodeRef& r) const { return alive(r.id) && nodes_[r.id].gen == r.gen; }
  NodeRef ref(NodeId v) const { return {v, nodes_[v].gen}; }
  const TreeNode& node(NodeId v) const { return nodes_[v]; }
  TreeNode& mutableNode(NodeId v) { return nodes_[v]; }
  Eigen::Vector2d pos(NodeId v) const { return posf(v).cast<double>(); }
  /// Position of v (m, world xy), as stored: the index keeps it, so no node holds a copy.
  const Eigen::Vector2f& posf(NodeId v) const { return index_.position(v); }
  bool isLeaf(NodeId v) const { return nodes_[v].first_child == kNoNode; }
  /// Slots in use (alive nodes).
  std::size_t size() const { return live_; }
  /// Nodes ever created.
  std::uint64_t created() const { return created_; }
  /// Upper bound (exclusive) of ids, for loops over all slots.
  NodeId idBound() const { return static_cast<NodeId>(nodes_.size()); }
  const SpatialHash& index() const { return index_; }

  /// Γ of v: the sum of edge_grad from the root (walks the branch).
  float gradToRoot(NodeId v) const;
  /// Ids from the root down to v (inclusive).
  void branch(NodeId v, std::vector<NodeId>& out) const;
  /// Calls f(child) for each child of v.
  template <class F>
  void forEachChild(NodeId v, F&& f) const {
    for (NodeId c = nodes_[v].first_child; c != kNoNode; c = nodes_[c].next_sibling) f(c);
  }
  /// Cost v would have under parent u (m).
  float costVia(NodeId u, const Eigen::Vector2f& p, float penalty) const {
    return nodes_[u].cost + (p - posf(u)).norm() * penalty;
  }

  /// Heap bytes held by the tree (node slots, free list, index, scratch).
  std::size_t bytes() const;
  /// Bytes of one node slot.
  static constexpr std::size_t nodeBytes() { return sizeof(TreeNode); }

  /// Checks the structural invariants: one root, acyclic, every live node reaches the root,
  /// children lists match parents, costs consistent (relative tolerance), the index holds exactly
  /// the live nodes. Returns "" when all hold, else the first violation.
  std::string checkInvariants() const;

 private:
  NodeId allocate();
  void link(NodeId child, NodeId parent);
  void unlink(NodeId child);
  void updateSubtreeCosts(NodeId v);

  std::vector<TreeNode> nodes_;
  std::vector<NodeId> free_;
  mutable std::vector<NodeId> scratch_;  // BFS / DFS stack, reused
  SpatialHash index_;
  NodeId root_ = kNoNode;
  std::size_t live_ = 0;
  std::uint64_t created_ = 0;
};

}  // namespace hapsim::planner
