#pragma once
// The bridge between a run and its pictures: converts engine types to render's plain scene
// input (render/ never sees engine/), adds the render flags to a command, and writes a run
// folder's final.png, frames/, video.mp4 and report.html.

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/terrain.h"
#include "engine/vehicle_def.h"
#include "render/output.h"
#include "render/report.h"
#include "render/scene.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"

namespace hapsim::cli {

/// The render flags of a command that writes a run folder.
struct RenderRunOptions {
  bool no_render = false;      ///< skip all EGL work (the report is still written)
  std::string layers = "all";  ///< comma list, see render::allLayers(); "-name" removes one
  int size = 1024;             ///< final.png and frames are size x size px
  double frames_every = 0;     ///< sim seconds between frames/NNNNNN.png; 0 = no frames
  bool video = false;          ///< encode frames into video.mp4 (frames every 1 s if none asked)
  double video_fps = 10;       ///< frames per second of video.mp4
};

/// Adds --no-render, --layers, --image-size, --frames-every, --video, --video-fps to `cmd`.
void addRenderOptions(CLI::App& cmd, RenderRunOptions& o);

/// The terrain's ground as a height raster: its grid when it has one (strided down to at most
/// kMaxRasterSide samples a side), else the mesh sampled on a regular grid (highest surface wins).
render::HeightRaster terrainRaster(const engine::Terrain& terrain);
/// Each obstacle's footprint as a bounding circle in xy.
std::vector<render::ObstacleMark> obstacleMarks(const engine::Terrain& terrain);

/// Multisampling of final.png (smooth edges) and of frames (llvmpipe pays ~3x for 4x MSAA, so
/// frames, which a run draws many of, go without).
inline constexpr int kFinalMsaa = 4, kFrameMsaa = 0;
/// Largest raster side handed to the renderer (samples).
inline constexpr int kMaxRasterSide = 2048;
/// Samples along the longer side when a non-grid mesh is rasterized.
inline constexpr int kMeshRasterSide = 512;

/// What a picture of a run shows besides the run folder's own files.
struct RunPicture {
  const engine::Terrain* terrain = nullptr;
  const engine::VehicleDef* vehicle =
      nullptr;  ///< footprint and tip limits; null: the default vehicle
  Eigen::Vector2d start{0, 0}, goal{0, 0};
  /// Frames drawn while the run went on (attachFrames); renderRun finishes them and makes
  /// video.mp4. Null: the run folder gets no frames (old ones are removed).
  render::FrameRenderer* frames = nullptr;
};

/// The picture of a loaded scenario's run: its terrain, vehicle, start and last goal (pointers into
/// `sc`, which must outlive it).
RunPicture runPicture(const scenarios::Scenario& sc);

/// Sim seconds between frames that `o` asks for: --frames-every, else 1 s with --video; 0: none.
double frameEvery(const RenderRunOptions& o);

/// What stays the same in every picture of a run: terrain, obstacles, start, goal, the name.
render::Scene baseScene(const RunPicture& picture, const std::string& scenario);

/// The frame for the moment `view` shows: the planner's DrawList (tree, graph, hazards,
/// candidates, subgoal, path), the trajectory so far, the vehicle footprint, the explored mask.
render::FrameState captureFrame(const scenarios::RunView& view);

/// Live frames: when `o` asks for frames and pictures, starts a FrameRenderer on `dir`/frames
/// and sets `observer` to hand it captureFrame() every frameEvery(o) of sim time and at the end.
/// Returns null (and leaves `observer` alone) otherwise.
std::unique_ptr<render::FrameRenderer> attachFrames(scenarios::RunObserver& observer,
                                                    const std::string& dir,
                                                    const RunPicture& picture,
                                                    const std::string& scenario,
                                                    const RenderRunOptions& o);

/// Tip limits for a run's report: the monitor's rule-1 limits and the statics of `vehicle`.
render::ReportLimits reportLimits(const engine::VehicleDef& vehicle);
/// The same for a run folder's result.json: its params.vehicle fields over the default vehicle.
render::ReportLimits reportLimits(const nlohmann::json& result);

/// Writes `dir`/final.png from the run's record (terrain, trajectory coloured by elevation, the
/// planner's state and the explored mask at the end, vehicle footprint, goal star, header),
/// finishes the run's frames/ and makes video.mp4 when asked, then `dir`/report.html, whose plots
/// read the folder's CSVs (write them first; result.json is `record`'s, a run writes it last).
/// Returns an exit code: 0, or kExitInternal when EGL is unavailable (one line on stderr; the
/// report is still written and says why).
int renderRun(const std::string& dir, const RunPicture& picture, const scenarios::RunRecord& record,
              const RenderRunOptions& o, bool quiet);

}  // namespace hapsim::cli
