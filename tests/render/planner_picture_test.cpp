// Renders the real planner's DrawList (HAP in its kinematic closed loop on the dead-end world)
// and checks that each planner layer lands on the picture, and only when switched on.

#include <gtest/gtest.h>

#include <cmath>

#include "planner/draw_planner.h"
#include "render/image.h"
#include "render/renderer.h"
#include "tests/planner/worlds.h"

namespace hapsim::render {
namespace {

namespace pt = planner::testing;
constexpr int kSize = 512;
constexpr int kCaptureTick = 150;  // well into the run: tree, graph and candidates exist

struct Capture {
  pt::World world = pt::deadEndWorld();
  DrawList overlays;
  std::vector<Eigen::Vector2d> trajectory;
};

const Capture& capture() {
  static const Capture c = [] {
    Capture cap;
    int tick = 0;
    const pt::LoopResult r =
        pt::runClosedLoop(cap.world, planner::HapParams{}, planner::FollowerParams{}, 1, {},
                          [&](const planner::Hap& hap, const planner::Plan& plan) {
                            if (++tick == kCaptureTick)
                              planner::drawPlanner(hap, plan, cap.overlays);
                          });
    cap.trajectory = r.trajectory;
    return cap;
  }();
  return c;
}

Scene sceneOf(const Capture& c) {
  Scene s;
  const GridMap& g = c.world.truth;
  s.terrain.nx = g.cols();
  s.terrain.ny = g.rows();
  s.terrain.dx = s.terrain.dy = g.resolution();
  s.terrain.origin = g.origin() + Eigen::Vector2d::Constant(0.5 * g.resolution());  // cell centres
  for (int iy = 0; iy < g.rows(); ++iy)
    for (int ix = 0; ix < g.cols(); ++ix) s.terrain.z.push_back(g.height(ix, iy));
  for (size_t i = 0; i < c.trajectory.size(); i += 10)
    s.trajectory.push_back({double(i), {c.trajectory[i].x(), c.trajectory[i].y(), 0}});
  s.goal = Eigen::Vector3d(c.world.goal.x(), c.world.goal.y(), 0);
  s.overlays = c.overlays;
  s.header.scenario = c.world.name;
  return s;
}

// pixels within `tol` of colour `c` blended over the background at its alpha
int countBlended(const Image& img, const Color& c, int tol = 4) {
  const float bg[3] = {0.93f, 0.93f, 0.92f};
  const float want[3] = {c.a * c.r + (1 - c.a) * bg[0], c.a * c.g + (1 - c.a) * bg[1],
                         c.a * c.b + (1 - c.a) * bg[2]};
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.pixel(x, y);
      bool ok = true;
      for (int k = 0; k < 3; ++k)
        ok = ok && std::abs(int(p[k]) - int(std::lround(want[k] * 255))) <= tol;
      n += ok;
    }
  return n;
}

Renderer& renderer() {
  static Renderer r;
  return r;
}

TEST(PlannerPicture, EachPlannerLayerShowsWhenOnAndOnlyThen) {
  const Capture& c = capture();
  ASSERT_FALSE(c.overlays.empty()) << "the loop ended before tick " << kCaptureTick;
  const Scene s = sceneOf(c);
  RenderOptions o;
  o.width = o.height = kSize;
  o.msaa_samples = 0;
  o.frame_cache = true;
  struct Case {
    const char* layer;
    Color color;
  };
  for (const Case& k :
       {Case{"tree", planner::palette::kTree}, Case{"graph", planner::palette::kGraph},
        Case{"window", planner::palette::kWindow}}) {
    o.layers = LayerSet::only({k.layer});
    EXPECT_GT(countBlended(renderer().render(s, o), k.color), 20) << k.layer;
    o.layers = LayerSet::parse(std::string("all,-terrain,-") + k.layer);
    EXPECT_LT(countBlended(renderer().render(s, o), k.color), 5)
        << k.layer << " drawn while switched off";
  }
  // the whole picture, for people to look at
  o.layers = LayerSet();
  o.msaa_samples = 4;
  writePng(::testing::TempDir() + "/planner_picture.png", renderer().render(s, o));
}

}  // namespace
}  // namespace hapsim::render
