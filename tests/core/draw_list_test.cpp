// DrawList: append keeps every kind of item in order, clear empties it.
#include "core/draw_list.h"

#include <gtest/gtest.h>

namespace hapsim {
namespace {

TEST(DrawList, AppendAndClear) {
  DrawList a;
  EXPECT_TRUE(a.empty());
  a.lines.push_back({{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()}, Color{}, 1.0f, "tree"});
  a.discs.push_back({Eigen::Vector3d::Zero(), 0.5, Color{1.0f, 0.0f, 0.0f, 1.0f}, true, "hazards"});
  DrawList b;
  b.points.push_back({{Eigen::Vector3d::UnitY()}, Color{}, 4.0f, "graph"});
  b.polylines.push_back(
      {{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY()}, Color{}, 2.0f, false, "path"});
  b.texts.push_back({Eigen::Vector3d::Zero(), "goal", Color{}, 12.0f, "subgoal"});
  b.discs.push_back({Eigen::Vector3d::UnitX(), 0.3, Color{}, false, "subgoal"});
  a.append(b);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a.lines.size(), 1u);
  EXPECT_EQ(a.points.size(), 1u);
  EXPECT_EQ(a.polylines.size(), 1u);
  EXPECT_EQ(a.texts.size(), 1u);
  ASSERT_EQ(a.discs.size(), 2u);
  EXPECT_EQ(a.discs[0].layer, "hazards");
  EXPECT_DOUBLE_EQ(a.discs[1].radius, 0.3);
  EXPECT_EQ(b.discs.size(), 1u);  // the source is left as it was
  a.clear();
  EXPECT_TRUE(a.empty());
}

}  // namespace
}  // namespace hapsim
