#include "planner/tree.h"

#include <cassert>
#include <cmath>
#include <sstream>

namespace hapsim::planner {

Tree::Tree(double index_cell) : index_(index_cell) {}

void Tree::clear() {
  for (NodeId v = 0; v < nodes_.size(); ++v) {
    if (!(nodes_[v].flags & kAlive)) continue;
    nodes_[v].flags = 0;
    ++nodes_[v].gen;
    free_.push_back(v);
  }
  index_.clear();
  root_ = kNoNode;
  live_ = 0;
}

NodeId Tree::allocate() {
  NodeId v;
  if (!free_.empty()) {
    v = free_.back();
    free_.pop_back();
  } else {
    v = static_cast<NodeId>(nodes_.size());
    nodes_.emplace_back();
  }
  const std::uint16_t gen = nodes_[v].gen;
  nodes_[v] = TreeNode{};
  nodes_[v].gen = gen;
  nodes_[v].flags = kAlive;
  ++live_;
  ++created_;
  return v;
}

NodeId Tree::addRoot(const Eigen::Vector2f& p) {
  assert(root_ == kNoNode);
  const NodeId v = allocate();
  root_ = v;
  index_.insert(v, p);
  return v;
}

void Tree::link(NodeId child, NodeId parent) {
  nodes_[child].parent = parent;
  nodes_[child].next_sibling = nodes_[parent].first_child;
  nodes_[parent].first_child = child;
}

void Tree::unlink(NodeId child) {
  const NodeId parent = nodes_[child].parent;
  if (parent == kNoNode) return;
  NodeId* link_to = &nodes_[parent].first_child;
  while (*link_to != child) {
    assert(*link_to != kNoNode);
    link_to = &nodes_[*link_to].next_sibling;
  }
  *link_to = nodes_[child].next_sibling;
  nodes_[child].parent = kNoNode;
  nodes_[child].next_sibling = kNoNode;
}

NodeId Tree::addChild(NodeId parent, const Eigen::Vector2f& p, float edge_grad, float penalty) {
  assert(alive(parent));
  const NodeId v = allocate();
  TreeNode& n = nodes_[v];
  n.edge_grad = edge_grad;
  n.penalty = penalty;
  n.cost = costVia(parent, p, penalty);
  link(v, parent);
  index_.insert(v, p);
  return v;
}

void Tree::updateSubtreeCosts(NodeId v) {
  // depth-first: each node's cost from its (already updated) parent
  scratch_.clear();
  scratch_.push_back(v);
  while (!scratch_.empty()) {
    const NodeId u = scratch_.back();
    scratch_.pop_back();
    TreeNode& n = nodes_[u];
    n.cost = n.parent == kNoNode ? 0.0f : costVia(n.parent, posf(u), n.penalty);
    for (NodeId c = n.first_child; c != kNoNode; c = nodes_[c].next_sibling) scratch_.push_back(c);
  }
}

void Tree::setParent(NodeId v, NodeId new_parent, float edge_grad) {
  assert(v != root_ && alive(v) && alive(new_parent) && v != new_parent);
  unlink(v);
  nodes_[v].edge_grad = edge_grad;
  link(v, new_parent);
  updateSubtreeCosts(v);
}

void Tree::removeSubtree(NodeId v, std::vector<NodeId>* removed) {
  assert(alive(v));
  unlink(v);
  if (v == root_) root_ = kNoNode;
  scratch_.clear();
  scratch_.push_back(v);
  while (!scratch_.empty()) {
    const NodeId u = scratch_.back();
    scratch_.pop_back();
    for (NodeId c = nodes_[u].first_child; c != kNoNode; c = nodes_[c].next_sibling)
      scratch_.push_back(c);
    index_.remove(u);
    TreeNode& n = nodes_[u];
    n.flags = 0;
    n.parent = n.first_child = n.next_sibling = kNoNode;
    ++n.gen;
    free_.push_back(u);
    --live_;
    if (removed) removed->push_back(u);
  }
}

void Tree::reroot(NodeId v) {
  assert(alive(v));
  if (v == root_) return;
  // reverse the chain v -> ... -> old root; each edge keeps its gradient, stored at its new child
  NodeId child = v;
  NodeId parent = nodes_[v].parent;
  float carried_grad = nodes_[v].edge_grad;
  unlink(v);
  while (parent != kNoNode) {
    const NodeId grand = nodes_[parent].parent;
    const float g = nodes_[parent].edge_grad;
    unlink(parent);
    link(parent, child);
    nodes_[parent].edge_grad = carried_grad;
    carried_grad = g;
    child = parent;
    parent = grand;
  }
  // penalties stay with their nodes: the soft penalty belongs to the arriving end of an edge
  nodes_[v].edge_grad = 0.0f;
  root_ = v;
  recomputeCosts();
}

void Tree::recomputeCosts() {
  if (root_ != kNoNode) updateSubtreeCosts(root_);
}

float Tree::gradToRoot(NodeId v) const {
  float g = 0.0f;
  for (NodeId u = v; nodes_[u].parent != kNoNode; u = nodes_[u].parent) g += nodes_[u].edge_grad;
  return g;
}

void Tree::branch(NodeId v, std::vector<NodeId>& out) const {
  out.clear();
  for (NodeId u = v; u != kNoNode; u = nodes_[u].parent) out.push_back(u);
  for (std::size_t i = 0, j = out.size(); i + 1 < j; ++i, --j) std::swap(out[i], out[j - 1]);
}

std::size_t Tree::bytes() const {
  return nodes_.capacity() * sizeof(TreeNode) + free_.capacity() * sizeof(NodeId) +
         scratch_.capacity() * sizeof(NodeId) + index_.bytes();
}

std::string Tree::checkInvariants() const {
  std::ostringstream err;
  if (root_ == kNoNode) {
    if (live_ != 0) err << "no root but " << live_ << " live nodes";
    return err.str();
  }
  if (!alive(root_) || nodes_[root_].parent != kNoNode) return "root is dead or has a parent";
  std::size_t live = 0;
  for (NodeId v = 0; v < nodes_.size(); ++v) {
    const TreeNode& n = nodes_[v];
    if (!(n.flags & kAlive)) {
      if (index_.contains(v)) err << "dead node " << v << " still indexed";
      continue;
    }
    ++live;
    if (!index_.contains(v)) return "live node " + std::to_string(v) + " not indexed";
    if (v == root_) continue;
    if (!alive(n.parent)) return "node " + std::to_string(v) + " has a dead parent";
    // walk to the root; a walk longer than the live count means a cycle
    std::size_t steps = 0;
    NodeId u = v;
    while (u != root_ && u != kNoNode && steps <= live_) u = nodes_[u].parent, ++steps;
    if (u != root_) return "node " + std::to_string(v) + " does not reach the root (cycle?)";
    // parent's child list contains v
    bool listed = false;
    forEachChild(n.parent, [&](NodeId c) { listed = listed || c == v; });
    if (!listed) return "node " + std::to_string(v) + " missing from its parent's children";
    const TreeNode& p = nodes_[n.parent];
    const float want = p.cost + (posf(v) - posf(n.parent)).norm() * n.penalty;
    if (std::fabs(n.cost - want) > 1e-4f * (1.0f + want))
      return "node " + std::to_string(v) + " cost " + std::to_string(n.cost) +
             " != " + std::to_string(want);
  }
  if (nodes_[root_].cost != 0.0f) return "root cost is not 0";
  if (live != live_) err << "live count " << live_ << " but " << live << " alive";
  if (index_.size() != live_) err << "index holds " << index_.size() << ", live " << live_;
  // children lists: every listed child names this parent
  for (NodeId v = 0; v < nodes_.size() && err.str().empty(); ++v) {
    if (!(nodes_[v].flags & kAlive)) continue;
    forEachChild(v, [&](NodeId c) {
      if (nodes_[c].parent != v && err.str().empty())
        err << "child " << c << " of " << v << " disagrees";
    });
  }
  return err.str();
}

}  // namespace hapsim::planner
