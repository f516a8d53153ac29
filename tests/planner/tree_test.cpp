// Tree storage: ids, free list and generations, cost propagation, re-rooting, invariants.
#include "planner/tree.h"

#include <gtest/gtest.h>

namespace hapsim::planner {
namespace {

// root (0,0) -> a (1,0) -> b (2,0) -> c (2,1); a -> d (1,1)
struct Small {
  Tree t{1.0};
  NodeId root, a, b, c, d;
  Small() {
    root = t.addRoot({0.0f, 0.0f});
    a = t.addChild(root, {1.0f, 0.0f}, 0.1f, 1.0f);
    b = t.addChild(a, {2.0f, 0.0f}, 0.2f, 1.0f);
    c = t.addChild(b, {2.0f, 1.0f}, 0.3f, 1.0f);
    d = t.addChild(a, {1.0f, 1.0f}, 0.4f, 2.0f);  // a soft penalty of 2 on d's edge
  }
};

TEST(Tree, CostsFollowParents) {
  Small s;
  EXPECT_FLOAT_EQ(s.t.node(s.c).cost, 3.0f);
  EXPECT_FLOAT_EQ(s.t.gradToRoot(s.c), 0.6f);
  EXPECT_FLOAT_EQ(s.t.node(s.d).cost, 1.0f + 2.0f);
  EXPECT_EQ(s.t.size(), 5u);
  EXPECT_EQ(s.t.checkInvariants(), "");
}

TEST(Tree, SetParentPropagatesToTheSubtree) {
  Small s;
  s.t.setParent(s.b, s.d, 0.0f);  // b under d: cost(d) + |b - d| = 3 + sqrt 2
  EXPECT_NEAR(s.t.node(s.b).cost, 3.0f + std::sqrt(2.0f), 1e-5);
  EXPECT_NEAR(s.t.node(s.c).cost, 4.0f + std::sqrt(2.0f), 1e-5);
  EXPECT_EQ(s.t.checkInvariants(), "");
}

TEST(Tree, RerootKeepsCostsConsistent) {
  Small s;
  s.t.reroot(s.c);
  EXPECT_EQ(s.t.root(), s.c);
  EXPECT_EQ(s.t.checkInvariants(), "");
  // the chain reversed: c -> b -> a -> root, and d still hangs off a
  EXPECT_EQ(s.t.node(s.b).parent, s.c);
  EXPECT_EQ(s.t.node(s.a).parent, s.b);
  EXPECT_EQ(s.t.node(s.root).parent, s.a);
  EXPECT_EQ(s.t.node(s.d).parent, s.a);
  EXPECT_FLOAT_EQ(s.t.node(s.c).cost, 0.0f);
  EXPECT_FLOAT_EQ(s.t.node(s.root).cost, 3.0f);
  EXPECT_FLOAT_EQ(s.t.node(s.d).cost, 2.0f + 2.0f);  // the penalty stays with d
  // each edge kept its gradient: the old c edge (0.3) now arrives at b
  EXPECT_FLOAT_EQ(s.t.node(s.b).edge_grad, 0.3f);
  EXPECT_FLOAT_EQ(s.t.gradToRoot(s.root), 0.3f + 0.2f + 0.1f);
  // and back again
  s.t.reroot(s.root);
  EXPECT_EQ(s.t.checkInvariants(), "");
  EXPECT_FLOAT_EQ(s.t.node(s.c).cost, 3.0f);
}

TEST(Tree, RemoveSubtreeFreesIdsAndBumpsGenerations) {
  Small s;
  const NodeRef old_b = s.t.ref(s.b);
  std::vector<NodeId> removed;
  s.t.removeSubtree(s.b, &removed);
  EXPECT_EQ(removed.size(), 2u);  // b and c
  EXPECT_EQ(s.t.size(), 3u);
  EXPECT_FALSE(s.t.alive(old_b));
  EXPECT_EQ(s.t.checkInvariants(), "");
  // the slot is reused with a new generation: the old reference stays dead
  const NodeId e = s.t.addChild(s.root, {0.0f, 1.0f}, 0.0f, 1.0f);
  const NodeId f = s.t.addChild(e, {0.0f, 2.0f}, 0.0f, 1.0f);
  EXPECT_TRUE((e == s.b || e == s.c) && (f == s.b || f == s.c));
  EXPECT_FALSE(s.t.alive(old_b));
  EXPECT_EQ(s.t.created(), 7u);
  EXPECT_EQ(s.t.index().size(), s.t.size());
}

TEST(Tree, InvariantsCatchABrokenCost) {
  Small s;
  s.t.mutableNode(s.c).cost += 1.0f;
  EXPECT_NE(s.t.checkInvariants(), "");
}

TEST(Tree, BranchRunsFromTheRoot) {
  Small s;
  std::vector<NodeId> br;
  s.t.branch(s.c, br);
  EXPECT_EQ(br, (std::vector<NodeId>{s.root, s.a, s.b, s.c}));
  EXPECT_LE(Tree::nodeBytes(), 40u);
}

}  // namespace
}  // namespace hapsim::planner
