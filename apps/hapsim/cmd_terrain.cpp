// hapsim terrain info|gen: inspect a terrain file; generate procedural terrains.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "apps/hapsim/commands.h"
#include "core/input_error.h"
#include "engine/terrain_gen.h"
#include "engine/terrain_io.h"
#include "engine/terrain_stats.h"

namespace hapsim::cli {
namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
  double scale = 1.0;
  std::string up_axis = "auto";
  std::string offset;  // "x,y,z"
  // meshes: name patterns (repeatable flags, or comma-separated)
  std::vector<std::string> obstacle_names, ground_names;
  // rasters
  std::string size;          // "x,y"
  std::string height_range;  // "min,max"
  std::string region;        // "x_min,y_min,x_max,y_max"
  double resample = 0;       // (m), used when given
  bool resample_given = false;
};

struct GenOptions {
  engine::TerrainGenOptions gen;
  // the options whose default depends on the kind: used when given
  double resolution = 0;  // (m)
  double angle_deg = 0;
  double size = 0;  // (m)
  int count = 0;
  bool resolution_given = false, angle_given = false, size_given = false, count_given = false;
  std::string out;
  bool json = false;
};

Eigen::Vector3d parseOffset(const std::string& s) {
  Eigen::Vector3d v(0, 0, 0);
  if (s.empty()) return v;
  std::istringstream in(s);
  char c1 = 0, c2 = 0;
  if (!(in >> v.x() >> c1 >> v.y() >> c2 >> v.z()) || c1 != ',' || c2 != ',' || !in.eof() ||
      !v.allFinite())
    throw InputError("--offset '" + s + "'; expected x,y,z in metres, e.g. 0,0,-1.5");
  return v;
}

// "a,b,..." with exactly n finite numbers
std::vector<double> parseList(const std::string& s, size_t n, const std::string& flag,
                              const std::string& expected) {
  std::vector<double> v;
  std::istringstream in(s);
  double x = 0;
  while (in >> x) {
    v.push_back(x);
    char c = 0;
    if (!(in >> c)) break;
    if (c != ',') {
      v.clear();
      break;
    }
  }
  bool ok = v.size() == n && in.eof() && !s.empty() && s.back() != ',';
  for (double d : v) ok = ok && std::isfinite(d);
  if (!ok) throw InputError(flag + " '" + s + "'; expected " + expected);
  return v;
}

engine::RasterLoadOptions parseRaster(const InfoOptions& o) {
  engine::RasterLoadOptions r;
  if (!o.size.empty()) {
    const auto v = parseList(o.size, 2, "--size", "x,y in metres, e.g. 50,50");
    r.size = Eigen::Vector2d(v[0], v[1]);
  }
  if (!o.height_range.empty()) {
    const auto v = parseList(o.height_range, 2, "--height-range", "min,max in metres, e.g. 0,4.8");
    r.height_range = Eigen::Vector2d(v[0], v[1]);
  }
  if (!o.region.empty()) {
    const auto v =
        parseList(o.region, 4, "--region", "x_min,y_min,x_max,y_max in metres, e.g. -10,-10,10,10");
    r.region = Eigen::AlignedBox2d(Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3]));
  }
  if (o.resample_given) r.resample = o.resample;
  return r;
}

nlohmann::json rasterJson(const engine::RasterInfo& r) {
  nlohmann::json j = {{"driver", r.driver},
                      {"pixels", {r.width, r.height}},
                      {"band_type", r.band_type},
                      {"heights", r.heights},
                      {"crs", r.crs},
                      {"frame", r.frame},
                      {"pixel_size_m", {r.pixel_dx, r.pixel_dy}},
                      {"map_centre", {r.map_centre.x(), r.map_centre.y()}},
                      {"window", {r.window[0], r.window[1], r.window[2], r.window[3]}},
                      {"nodata_cells", r.nodata_cells}};
  j["nodata"] = nullptr;
  if (r.nodata && std::isfinite(*r.nodata)) j["nodata"] = *r.nodata;
  if (r.nodata && std::isnan(*r.nodata)) j["nodata"] = "nan";
  return j;
}

engine::UpAxis parseUpAxis(const std::string& s) {
  if (s == "auto") return engine::UpAxis::kAuto;
  if (s == "y") return engine::UpAxis::kY;
  if (s == "z") return engine::UpAxis::kZ;
  throw InputError("--up-axis '" + s + "'; expected auto, y or z");
}

nlohmann::json statsJson(const engine::Terrain& t, const engine::TerrainStats& s) {
  return {{"source", t.source},
          {"min_xy", {s.min_xy.x(), s.min_xy.y()}},
          {"max_xy", {s.max_xy.x(), s.max_xy.y()}},
          {"size_xy", {s.size().x(), s.size().y()}},
          {"z_min", s.z_min},
          {"z_max", s.z_max},
          {"vertices", s.vertices},
          {"triangles", s.triangles},
          {"area_m2", s.area_m2},
          {"slope_mean_deg", s.slope_mean_deg},
          {"slope_median_deg", s.slope_median_deg},
          {"slope_p95_deg", s.slope_p95_deg},
          {"slope_max_deg", s.slope_max_deg},
          {"dropped_degenerate", s.dropped_degenerate},
          {"obstacles", s.obstacles},
          {"obstacle_triangles", s.obstacle_triangles},
          {"grid", s.grid},
          {"grid_nx", s.grid_nx},
          {"grid_ny", s.grid_ny},
          {"grid_dx", s.grid_dx},
          {"grid_dy", s.grid_dy},
          {"warnings", t.warnings},
          {"raster", t.raster ? rasterJson(*t.raster) : nlohmann::json(nullptr)}};
}

void printText(const engine::Terrain& t, const engine::TerrainStats& s) {
  std::printf("source      %s\n", t.source.c_str());
  std::printf("extent      %.3f x %.3f m  (x %.3f..%.3f, y %.3f..%.3f)\n", s.size().x(),
              s.size().y(), s.min_xy.x(), s.max_xy.x(), s.min_xy.y(), s.max_xy.y());
  std::printf("height      %.3f..%.3f m\n", s.z_min, s.z_max);
  std::printf("ground      %ld vertices, %ld triangles, %.1f m^2\n", s.vertices, s.triangles,
              s.area_m2);
  std::printf("slope       mean %.1f, median %.1f, p95 %.1f, max %.1f deg (area-weighted)\n",
              s.slope_mean_deg, s.slope_median_deg, s.slope_p95_deg, s.slope_max_deg);
  if (s.grid)
    std::printf("grid        %d x %d samples, %.5f x %.5f m (heightfield)\n", s.grid_nx, s.grid_ny,
                s.grid_dx, s.grid_dy);
  else
    std::printf("grid        no (triangle mesh)\n");
  std::printf("obstacles   %d (%ld triangles)\n", s.obstacles, s.obstacle_triangles);
  std::printf("dropped     %d degenerate triangles\n", s.dropped_degenerate);
  if (t.raster) {
    const engine::RasterInfo& r = *t.raster;
    std::printf("raster      %s, %d x %d pixels, %s (%s), window %d,%d %dx%d\n", r.driver.c_str(),
                r.width, r.height, r.band_type.c_str(),
                r.heights == "dn" ? "pixel values onto height_range" : "heights", r.window[0],
                r.window[1], r.window[2], r.window[3]);
    std::printf("frame       %s\n", r.frame.c_str());
    if (r.nodata_cells > 0)
      std::printf("nodata      %ld cells filled (value %g)\n", r.nodata_cells,
                  r.nodata.value_or(NAN));
  }
  for (const auto& w : t.warnings) std::printf("warning     %s\n", w.c_str());
}

int runInfo(const InfoOptions& o) {
  engine::TerrainLoadOptions lo;
  lo.scale = o.scale;
  lo.up_axis = parseUpAxis(o.up_axis);
  lo.offset = parseOffset(o.offset);
  lo.raster = parseRaster(o);
  lo.obstacle_names = o.obstacle_names;
  lo.ground_names = o.ground_names;
  const engine::Terrain t = engine::loadTerrain(o.file, lo);
  const engine::TerrainStats s = engine::terrainStats(t);
  if (o.json)
    std::cout << statsJson(t, s).dump() << "\n";
  else
    printText(t, s);
  return kExitOk;
}

int runGen(GenOptions o) {
  if (o.resolution_given) o.gen.resolution = o.resolution;
  if (o.angle_given) o.gen.angle_deg = o.angle_deg;
  if (o.size_given) o.gen.size = o.size;
  if (o.count_given) o.gen.count = o.count;
  const engine::Terrain t = engine::generateTerrain(o.gen);
  engine::writeTerrain(t, o.out);
  const engine::TerrainStats s = engine::terrainStats(t);
  if (o.json) {
    nlohmann::json j = statsJson(t, s);
    j["out"] = o.out;
    j["seed"] = o.gen.seed;
    j["kind"] = o.gen.kind;
    std::cout << j.dump() << "\n";
  } else {
    std::printf("wrote %s\n", o.out.c_str());
    printText(t, s);
  }
  return kExitOk;
}

}  // namespace

void addTerrainCommand(CLI::App& parent, Runner& run) {
  auto* terrain = parent.add_subcommand("terrain", "Inspect or generate terrains");
  terrain->require_subcommand(1);

  auto info = std::make_shared<InfoOptions>();
  auto* ci = terrain->add_subcommand(
      "info",
      "Extent, heights, triangles and slopes of a terrain file (OBJ, PLY, STL, DAE, glTF; PNG, "
      "BMP, GeoTIFF, ESRI ASCII and other GDAL rasters)");
  ci->add_option("file", info->file, "terrain file")->required();
  ci->add_flag("--json", info->json, "print one JSON object");
  ci->add_option("--scale", info->scale, "multiply coordinates after the file's own unit");
  ci->add_option("--up-axis", info->up_axis, "up axis of the file's coordinates: auto, y or z");
  ci->add_option("--offset", info->offset, "x,y,z added last, in metres (Z up)");
  ci->add_option("--obstacle-names", info->obstacle_names,
                 "mesh: node/mesh name patterns (* and ?) that are obstacles, comma-separated")
      ->delimiter(',');
  ci->add_option("--ground-names", info->ground_names,
                 "mesh: node/mesh name patterns that are ground (win over the obstacle rules)")
      ->delimiter(',');
  ci->add_option("--size", info->size,
                 "raster: x,y in m from the first to the last sample (required for images)");
  ci->add_option("--height-range,--z-range", info->height_range,
                 "raster: min,max in m for pixel values 0 and full scale (8/16-bit images)");
  ci->add_option("--region", info->region,
                 "raster: crop x_min,y_min,x_max,y_max in m, in the raster's centred frame");
  auto* resample = ci->add_option("--resample", info->resample, "raster: sample spacing in m");
  ci->callback([&run, info, resample] {
    info->resample_given = resample->count() > 0;
    run = [info] { return runInfo(*info); };
  });

  auto gen = std::make_shared<GenOptions>();
  auto* cg = terrain->add_subcommand("gen", "Generate a seeded procedural terrain file");
  cg->add_option("kind", gen->gen.kind,
                 "hills, forest, ramp, tilt_table, flat, pits, terrace, knife_ridge or boulders")
      ->required();
  cg->add_option("--out", gen->out, "file to write (.ply for ground only, .glb with obstacles)")
      ->required();
  cg->add_option("--seed", gen->gen.seed, "random seed (default 1, as the committed assets)");
  auto* res = cg->add_option("--resolution", gen->resolution,
                             "grid spacing in m (default 0.1; forest 0.125)");
  auto* angle = cg->add_option(
      "--angle", gen->angle_deg,
      "ramp incline / tilt_table tilt in deg (20); knife_ridge flank angle in deg (50)");
  cg->add_option("--length", gen->gen.length, "ramp: horizontal length of the incline in m (10)");
  cg->add_option("--width", gen->gen.width, "ramp: width in m (4)");
  auto* size = cg->add_option(
      "--size", gen->size,
      "side of the square in m: flat, tilt_table (10); pits, terrace, knife_ridge, boulders (30)");
  cg->add_option("--amplitude", gen->gen.amplitude,
                 "pits, boulders: peak-to-peak height of the rolling top in m (0: flat)");
  auto* count = cg->add_option("--count", gen->count,
                               "pits: pits per side of the grid (1); boulders: boulders (60)");
  cg->add_option("--pit-size", gen->gen.pit_size, "pits: side of each square pit in m (5)");
  cg->add_option("--depth", gen->gen.depth, "pits: depth of the floors in m (2)");
  cg->add_option("--ramp-deg", gen->gen.ramp_deg,
                 "pits: incline of a 2 m wide ramp down each pit's west wall in deg (0: none)");
  cg->add_option("--steps", gen->gen.steps, "terrace: steps up to the plateau (2)");
  cg->add_option("--step-height", gen->gen.step_height, "terrace: rise of each step in m (0.5)");
  cg->add_option("--ramp-width", gen->gen.ramp_width,
                 "terrace: width in m of a smooth incline along the +y edge (0: none)");
  cg->add_option("--height", gen->gen.height, "knife_ridge: crest height in m (3)");
  cg->add_option("--crest-width", gen->gen.crest_width,
                 "knife_ridge: width of a flat crest in m (0: sharp)");
  cg->add_option("--pass-width", gen->gen.pass_width,
                 "knife_ridge: width of a pass at y = 0 cut to the ground in m (0: none)");
  cg->add_option("--radius-min", gen->gen.radius_min,
                 "boulders: least footprint radius in m (0.3)");
  cg->add_option("--radius-max", gen->gen.radius_max,
                 "boulders: largest footprint radius in m (0.8)");
  cg->add_option("--height-min", gen->gen.height_min, "boulders: least height in m (0.2)");
  cg->add_option("--height-max", gen->gen.height_max, "boulders: largest height in m (0.6)");
  cg->add_flag("--json", gen->json, "print one JSON object");
  cg->callback([&run, gen, res, angle, size, count] {
    gen->resolution_given = res->count() > 0;
    gen->angle_given = angle->count() > 0;
    gen->size_given = size->count() > 0;
    gen->count_given = count->count() > 0;
    run = [gen] { return runGen(*gen); };
  });
}

}  // namespace hapsim::cli
