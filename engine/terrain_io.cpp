#include "engine/terrain_io.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>

#include <Eigen/SVD>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>

#include "core/input_error.h"
#include "core/units.h"
#include "engine/bounded_io.h"
#include "engine/isolated.h"
#include "engine/scene_check.h"
#include "engine/terrain_raster.h"
#include "engine/text.h"

namespace hapsim::engine {
namespace {

// prefixes (lowercase) of node or mesh names that make an obstacle
constexpr const char* kObstaclePrefixes[] = {"tree", "rock", "obstacle"};
// formats we read, by extension
constexpr const char* kExtensions[] = {".obj", ".ply", ".stl", ".dae", ".gltf", ".glb"};
// vertices on a grid may sit this far (relative to the coordinate magnitude) from the lattice;
// float rounding of a written grid is ~6e-8 relative
constexpr double kGridRelTolerance = 2e-6;

using Mat4 = Eigen::Matrix4d;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

bool isObstacleName(const std::string& name) {
  const std::string n = lower(name);
  for (const char* p : kObstaclePrefixes)
    if (n.rfind(p, 0) == 0) return true;
  return false;
}

bool matchesAny(const std::vector<std::string>& patterns, const std::string& name) {
  for (const std::string& p : patterns)
    if (globMatch(p, name)) return true;
  return false;
}

// every node name below the root and every mesh name, sorted, without repeats or empty names
void collectNames(const aiNode& node, bool is_root, std::vector<std::string>& out) {
  if (!is_root && node.mName.length > 0) out.emplace_back(node.mName.C_Str());
  for (unsigned i = 0; i < node.mNumChildren; ++i) collectNames(*node.mChildren[i], false, out);
}

std::vector<std::string> sceneNames(const aiScene& scene) {
  std::vector<std::string> names;
  collectNames(*scene.mRootNode, true, names);
  for (unsigned m = 0; m < scene.mNumMeshes; ++m)
    if (scene.mMeshes[m]->mName.length > 0) names.emplace_back(scene.mMeshes[m]->mName.C_Str());
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

// a pattern that matches no name in the file is a typo, not a choice: refuse it, listing names
void checkPatternsMatch(const aiScene& scene, const TerrainLoadOptions& opt,
                        const std::string& path) {
  if (opt.obstacle_names.empty() && opt.ground_names.empty()) return;
  const std::vector<std::string> names = sceneNames(scene);
  auto check = [&](const std::vector<std::string>& patterns, const char* key) {
    for (const std::string& p : patterns) {
      if (std::any_of(names.begin(), names.end(),
                      [&](const std::string& n) { return globMatch(p, n); }))
        continue;
      constexpr size_t kListed = 10;
      std::string list;
      for (size_t i = 0; i < names.size() && i < kListed; ++i) list += (i ? ", " : "") + names[i];
      if (names.size() > kListed)
        list += ", ... " + std::to_string(names.size() - kListed) + " more";
      fail(path, std::string(key) + " pattern '" + p +
                     "' matches no node or mesh name in the file; expected a pattern for one of " +
                     (names.empty() ? "its names (it has none)" : "its names: " + list));
    }
  };
  check(opt.ground_names, "ground_names");
  check(opt.obstacle_names, "obstacle_names");
}

// levels of nodes below and including `root`, without recursing
int nodeDepth(const aiNode& root) {
  std::vector<std::pair<const aiNode*, int>> stack{{&root, 1}};
  int deepest = 0;
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    deepest = std::max(deepest, depth);
    for (unsigned i = 0; i < node->mNumChildren; ++i)
      stack.emplace_back(node->mChildren[i], depth + 1);
  }
  return deepest;
}

Mat4 toEigen(const aiMatrix4x4& m) {
  Mat4 r;
  r << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return r;
}

// maps Y-up coordinates to Z-up: (x, y, z) -> (x, -z, y)
Eigen::Matrix3d yUpToZUp() {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return m;
}

bool isDegenerate(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double twice_area = (b - a).cross(c - a).norm();
  const double longest2 =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return !(twice_area > kDegenerateRatio * longest2);
}

void checkFaces(const aiMesh& mesh, const std::string& path) {
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices == 0 || !face.mIndices)
      fail(path, "mesh '" + std::string(mesh.mName.C_Str()) + "' face " + std::to_string(f) +
                     " has no vertex indices; expected a point, line or polygon");
    for (unsigned k = 0; k < face.mNumIndices; ++k)
      if (face.mIndices[k] >= mesh.mNumVertices)
        fail(path, "mesh '" + std::string(mesh.mName.C_Str()) + "' face " + std::to_string(f) +
                       " uses vertex " + std::to_string(face.mIndices[k]) +
                       "; expected one of its " + std::to_string(mesh.mNumVertices) + " vertices");
  }
}

void checkFinite(const aiMesh& mesh, const std::string& path) {
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    const aiVector3D& p = mesh.mVertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      fail(path, "mesh '" + std::string(mesh.mName.C_Str()) + "' vertex " + std::to_string(v) +
                     " is (" + fmt(p.x) + ", " + fmt(p.y) + ", " + fmt(p.z) +
                     "); expected finite coordinates");
  }
}

// walks the scene graph, splitting meshes into ground and obstacles in hapsim's frame
class SceneCollector {
 public:
  // `axes`: the rotation from file axes to hapsim's (obstacle frames are re-expressed Z up)
  SceneCollector(const aiScene& scene, const std::string& path, const Eigen::Matrix3d& axes,
                 const TerrainLoadOptions& opt)
      : scene_(scene), path_(path), axes_(axes), opt_(opt) {}

  // the outermost name that decides a role decides it for everything below. The root node is
  // assimp's container for the whole scene (named after the file for OBJ, "ROOT" for glTF with
  // several top nodes, "<STL_BINARY>", COLLADA's visual scene): as an obstacle it would leave no
  // ground, so its name never decides
  void walk(const aiNode& node, const Mat4& parent, bool is_root) {
    const Mat4 world = parent * toEigen(node.mTransformation);
    const MeshRole role = is_root ? MeshRole::kNone : nameRole(node.mName.C_Str(), opt_);
    if (role == MeshRole::kObstacle) {
      addObstacle(node.mName.C_Str(), node, world);
      return;
    }
    if (role == MeshRole::kGround) {
      appendSubtree(node, world, ground);
      return;
    }
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
      const aiMesh& mesh = *scene_.mMeshes[node.mMeshes[i]];
      if (nameRole(mesh.mName.C_Str(), opt_) == MeshRole::kObstacle) {
        Obstacle ob = startObstacle(mesh.mName.C_Str(), world);
        appendMesh(mesh, ob.pose.inverse().matrix() * world, ob.mesh);
        finishObstacle(std::move(ob));
      } else {
        appendMesh(mesh, world, ground);
      }
    }
    for (unsigned i = 0; i < node.mNumChildren; ++i) walk(*node.mChildren[i], world, false);
  }

  TriangleMesh ground;
  std::vector<Obstacle> obstacles;
  int dropped_degenerate = 0;
  int ignored_primitives = 0;  // points and lines
  long faces_seen = 0;

 private:
  // pose = the node frame without its scale (polar decomposition); the mesh keeps the scale
  Obstacle startObstacle(const std::string& name, const Mat4& world) const {
    Obstacle ob;
    ob.name = name;
    const Eigen::Matrix3d a = world.block<3, 3>(0, 0);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
    if (r.determinant() < 0) r = -r;           // a mirrored frame keeps a proper rotation
    ob.pose.linear() = r * axes_.transpose();  // identity for a node without its own rotation
    ob.pose.translation() = world.block<3, 1>(0, 3);
    return ob;
  }

  void finishObstacle(Obstacle ob) {
    if (ob.mesh.triangles.empty()) return;  // counted as dropped or ignored already
    if (obstacles.size() >= static_cast<size_t>(kMaxObstacles))
      fail(path_, "more than " + std::to_string(kMaxObstacles) +
                      " obstacle meshes (tree*/rock*/obstacle* or obstacle_names); expected at "
                      "most " +
                      std::to_string(kMaxObstacles));
    obstacles.push_back(std::move(ob));
  }

  void addObstacle(const std::string& name, const aiNode& node, const Mat4& world) {
    Obstacle ob = startObstacle(name, world);
    appendSubtree(node, ob.pose.inverse().matrix() * world, ob.mesh);
    finishObstacle(std::move(ob));
  }

  void appendSubtree(const aiNode& node, const Mat4& to_local, TriangleMesh& out) {
    for (unsigned i = 0; i < node.mNumMeshes; ++i)
      appendMesh(*scene_.mMeshes[node.mMeshes[i]], to_local, out);
    for (unsigned i = 0; i < node.mNumChildren; ++i) {
      const aiNode& child = *node.mChildren[i];
      appendSubtree(child, to_local * toEigen(child.mTransformation), out);
    }
  }

  void appendMesh(const aiMesh& mesh, const Mat4& xf, TriangleMesh& out) {
    const auto base = static_cast<uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Eigen::Vector4d q = xf * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
      if (!q.head<3>().allFinite())  // finite in the file, overflowed by the scale
        fail(path_, "mesh '" + std::string(mesh.mName.C_Str()) + "' vertex " + std::to_string(v) +
                        " is (" + fmt(q.x()) + ", " + fmt(q.y()) + ", " + fmt(q.z()) +
                        ") after scaling; expected finite coordinates");
      out.vertices.push_back(q.head<3>().cast<float>());
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      ++faces_seen;
      if (face.mNumIndices != 3) {
        ++ignored_primitives;
        continue;
      }
      const std::array<uint32_t, 3> t{base + face.mIndices[0], base + face.mIndices[1],
                                      base + face.mIndices[2]};
      const auto& vs = out.vertices;
      if (isDegenerate(vs[t[0]].cast<double>(), vs[t[1]].cast<double>(), vs[t[2]].cast<double>())) {
        ++dropped_degenerate;
        continue;
      }
      out.triangles.push_back(t);
    }
  }

  const aiScene& scene_;
  const std::string& path_;
  Eigen::Matrix3d axes_;
  const TerrainLoadOptions& opt_;
};

// drops vertices no triangle uses, keeping the order of the rest
void compact(TriangleMesh& m) {
  std::vector<uint32_t> remap(m.vertices.size(), UINT32_MAX);
  for (const auto& t : m.triangles)
    for (uint32_t i : t) remap[i] = 0;
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(m.vertices.size());
  for (size_t i = 0; i < m.vertices.size(); ++i)
    if (remap[i] == 0) {
      remap[i] = static_cast<uint32_t>(kept.size());
      kept.push_back(m.vertices[i]);
    }
  for (auto& t : m.triangles)
    for (uint32_t& i : t) i = remap[i];
  m.vertices = std::move(kept);
}

Eigen::Vector3d triNormal(const TriangleMesh& m, const std::array<uint32_t, 3>& t) {
  const Eigen::Vector3d a = m.vertices[t[0]].cast<double>();
  return (m.vertices[t[1]].cast<double>() - a).cross(m.vertices[t[2]].cast<double>() - a);
}

// ground faces up (counter-clockwise seen from +Z); returns how many triangles were turned
int windUpward(TriangleMesh& m) {
  int turned = 0;
  for (auto& t : m.triangles)
    if (triNormal(m, t).z() < 0) {
      std::swap(t[1], t[2]);
      ++turned;
    }
  return turned;
}

void checkTerrainLike(const Terrain& t, const std::string& path) {
  Eigen::AlignedBox3f box;
  for (const auto& v : t.ground.vertices) box.extend(v);
  for (const auto& ob : t.obstacles)
    for (const auto& v : ob.mesh.vertices) box.extend((ob.pose * v.cast<double>()).cast<float>());
  const Eigen::Vector3f size = box.sizes();
  if (size.maxCoeff() > kMaxTerrainExtentM)
    fail(path, "extent " + fmt(size.x()) + " x " + fmt(size.y()) + " x " + fmt(size.z()) +
                   " m; expected at most " + fmt(kMaxTerrainExtentM) +
                   " m per axis (wrong units? try --scale)");
  double total = 0, vertical = 0;
  const double cos_vertical = std::cos(degToRad(kVerticalSlopeDeg));
  for (const auto& tri : t.ground.triangles) {
    const Eigen::Vector3d n = triNormal(t.ground, tri);
    const double area = 0.5 * n.norm();
    total += area;
    if (std::abs(n.z()) < cos_vertical * n.norm()) vertical += area;
  }
  if (vertical > kMaxVerticalAreaFraction * total)
    fail(path, fmt(100.0 * vertical / total) + "% of the ground area is steeper than " +
                   fmt(kVerticalSlopeDeg) + " deg; expected at most " +
                   fmt(100.0 * kMaxVerticalAreaFraction) +
                   "% (not terrain-like: wrong up axis? try --up-axis)");
}

// the format's own rule for the up axis of the coordinates assimp hands us
bool formatIsYUp(const std::string& ext) {
  return ext == ".dae" || ext == ".gltf" || ext == ".glb";
}

// Terrain <-> bytes, for the way back from the child process that runs importMesh: plain
// fields in this machine's byte order (the bytes never leave the process pair)
class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<uint64_t>(v.size()));
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& v) {
    pod(static_cast<uint64_t>(v.size()));
    out.append(v);
  }
  void mesh(const TriangleMesh& m) {
    vec(m.vertices);
    vec(m.triangles);
  }
  std::string out;
};

class Reader {
 public:
  explicit Reader(const std::string& in) : in_(in) {}
  template <class T>
  T pod() {
    T v;
    take(&v, sizeof v);
    return v;
  }
  template <class T>
  std::vector<T> vec() {
    std::vector<T> v(pod<uint64_t>());
    take(v.data(), v.size() * sizeof(T));
    return v;
  }
  std::string str() {
    std::string v(pod<uint64_t>(), '\0');
    take(v.data(), v.size());
    return v;
  }
  TriangleMesh mesh() {
    TriangleMesh m;
    m.vertices = vec<Eigen::Vector3f>();
    m.triangles = vec<std::array<uint32_t, 3>>();
    return m;
  }

 private:
  void take(void* to, size_t n) {
    if (n > in_.size() - at_) throw std::runtime_error("short terrain record from the mesh reader");
    std::memcpy(to, in_.data() + at_, n);
    at_ += n;
  }
  const std::string& in_;
  size_t at_ = 0;
};

std::string encodeTerrain(const Terrain& t) {
  Writer w;
  w.str(t.source);
  w.mesh(t.ground);
  w.pod(static_cast<uint64_t>(t.obstacles.size()));
  for (const Obstacle& ob : t.obstacles) {
    w.str(ob.name);
    w.mesh(ob.mesh);
    w.pod(ob.pose.matrix());
  }
  w.pod(t.friction);
  w.pod(t.dropped_degenerate);
  w.pod(static_cast<uint64_t>(t.warnings.size()));
  for (const std::string& line : t.warnings) w.str(line);
  return std::move(w.out);
}

Terrain decodeTerrain(const std::string& bytes) {
  Reader r(bytes);
  Terrain t;
  t.source = r.str();
  t.ground = r.mesh();
  t.obstacles.resize(r.pod<uint64_t>());
  for (Obstacle& ob : t.obstacles) {
    ob.name = r.str();
    ob.mesh = r.mesh();
    ob.pose.matrix() = r.pod<Eigen::Matrix4d>();
  }
  t.friction = r.pod<double>();
  t.dropped_degenerate = r.pod<int>();
  t.warnings.resize(r.pod<uint64_t>());
  for (std::string& line : t.warnings) line = r.str();
  return t;
}

// the child's limits: the defaults, or HAPSIM_MESH_CPU_S / HAPSIM_MESH_MEMORY_MB
IsolationLimits meshImportLimits() {
  IsolationLimits limits;
  auto read = [](const char* name, double& value) {
    const char* text = std::getenv(name);
    if (!text || !*text) return;
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (*end != '\0' || !std::isfinite(v) || v <= 0)
      throw InputError(std::string(name) + "='" + text + "'; expected a number > 0");
    value = v;
  };
  read("HAPSIM_MESH_CPU_S", limits.cpu_s);
  read("HAPSIM_MESH_MEMORY_MB", limits.memory_mb);
  return limits;
}

// assimp's part of loadTerrain, run in a child process (engine/isolated.h): read the file, check
// what the reader built, and split it into ground and obstacles; everything but the grid
Terrain importMesh(const std::string& path, const std::string& ext, const TerrainLoadOptions& opt) {
  Assimp::Importer importer;
  // drop what terrain does not need, so identical positions join across faces (STL normals)
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                  aiComponent_COLORS | aiComponent_TEXCOORDS |
                                  aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                  aiComponent_TEXTURES | aiComponent_LIGHTS | aiComponent_CAMERAS);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_USE_COLLADA_NAMES, true);
  if (opt.up_axis != UpAxis::kAuto)
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // vertices are checked before they are joined: joining treats NaN as equal to anything
  auto* io = new BoundedIOSystem(path);  // the importer owns it
  importer.SetIOHandler(io);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_RemoveComponent | aiProcess_ValidateDataStructure);
  if (!io->overrun().empty())
    fail(path, "cannot read: " + io->overrun() + "; expected counts and sizes that fit the file");
  if (!scene || !scene->mRootNode)
    fail(path, "cannot read (" + oneLine(importer.GetErrorString()) + "); expected a valid " +
                   ext.substr(1) + " file");
  // faces are checked before triangulating: assimp's validation lets a face without indices
  // through when the reader left the mesh's primitive types unset (PLY), and its triangulation
  // then aborts the process on an assert
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) checkFaces(*scene->mMeshes[m], path);
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate);
  if (!scene) fail(path, "cannot read (" + oneLine(importer.GetErrorString()) + ")");
  // the walks below recurse per level: bound them whatever the reader built (not counting the
  // root assimp adds above the file's own nodes)
  if (const int depth = nodeDepth(*scene->mRootNode) - 1; depth > kMaxSceneDepth)
    fail(path, "scene graph " + std::to_string(depth) + " nodes deep; expected at most " +
                   std::to_string(kMaxSceneDepth));
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) checkFinite(*scene->mMeshes[m], path);
  scene = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices);
  if (!scene) fail(path, "cannot read (" + oneLine(importer.GetErrorString()) + ")");

  // file coordinates -> hapsim's frame: axis, then scale, then offset
  const bool y_up = opt.up_axis == UpAxis::kAuto ? formatIsYUp(ext) : opt.up_axis == UpAxis::kY;
  const Eigen::Matrix3d axes = y_up ? yUpToZUp() : Eigen::Matrix3d::Identity();
  Mat4 base = Mat4::Identity();
  base.block<3, 3>(0, 0) = opt.scale * axes;
  base.block<3, 1>(0, 3) = opt.offset;

  checkPatternsMatch(*scene, opt, path);
  SceneCollector collect(*scene, path, axes, opt);
  collect.walk(*scene->mRootNode, base, true);

  Terrain t;
  t.source = path;
  t.ground = std::move(collect.ground);
  t.obstacles = std::move(collect.obstacles);
  t.dropped_degenerate = collect.dropped_degenerate;
  if (collect.faces_seen == 0) fail(path, "no triangles (empty mesh); expected a terrain surface");
  if (t.ground.triangles.empty() && t.obstacles.empty() && collect.dropped_degenerate > 0)
    fail(path, "all " + std::to_string(collect.dropped_degenerate) +
                   " triangles are degenerate (zero area); expected a surface");
  if (t.ground.triangles.empty())
    fail(path, "no ground triangles (" + std::to_string(t.obstacles.size()) +
                   " obstacle meshes named tree*/rock*/obstacle*" +
                   (opt.obstacle_names.empty() ? "" : " or by obstacle_names") + ", " +
                   std::to_string(collect.ignored_primitives) +
                   " points/lines); expected at least one other triangle mesh as ground (or "
                   "ground_names naming the ground's meshes)");

  compact(t.ground);
  for (auto& ob : t.obstacles) compact(ob.mesh);
  checkTerrainLike(t, path);

  if (t.dropped_degenerate > 0)
    t.warnings.push_back("dropped " + std::to_string(t.dropped_degenerate) +
                         " degenerate triangles");
  if (collect.ignored_primitives > 0)
    t.warnings.push_back("ignored " + std::to_string(collect.ignored_primitives) +
                         " point/line primitives");
  if (const int turned = windUpward(t.ground); turned > 0)
    t.warnings.push_back("turned " + std::to_string(turned) +
                         " downward-facing ground triangles to face up");
  return t;
}

}  // namespace

bool globMatch(std::string_view pattern, std::string_view name) {
  auto same = [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) ==
           std::tolower(static_cast<unsigned char>(b));
  };
  // greedy with one backtrack point: on a mismatch, let the last `*` swallow one more character.
  // Earlier stars never need revisiting, so this is O(|pattern| * |name|) at worst.
  size_t p = 0, n = 0;
  size_t star = std::string_view::npos, resume = 0;
  while (n < name.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      resume = n;
    } else if (p < pattern.size() && (pattern[p] == '?' || same(pattern[p], name[n]))) {
      ++p;
      ++n;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      n = ++resume;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

MeshRole nameRole(const std::string& name, const TerrainLoadOptions& opt) {
  if (name.empty()) return MeshRole::kNone;
  if (matchesAny(opt.ground_names, name)) return MeshRole::kGround;
  if (matchesAny(opt.obstacle_names, name) || isObstacleName(name)) return MeshRole::kObstacle;
  return MeshRole::kNone;
}

Terrain loadTerrain(const std::string& path, const TerrainLoadOptions& opt) {
  namespace fs = std::filesystem;
  if (isRasterPath(path)) {
    if (!opt.obstacle_names.empty() || !opt.ground_names.empty())
      fail(path,
           "obstacle_names and ground_names name the meshes of a mesh file (.obj .ply .stl .dae "
           ".gltf .glb); expected none for a raster terrain");
    return loadRasterTerrain(path, opt);
  }
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file; expected a terrain mesh file");
  if (!fs::is_regular_file(path, ec))
    fail(path, "not a regular file; expected a terrain mesh file");
  const std::string ext = lower(fs::path(path).extension().string());
  if (std::find(std::begin(kExtensions), std::end(kExtensions), ext) == std::end(kExtensions)) {
    std::string all;
    for (const char* e : kExtensions) all += std::string(" ") + e;
    for (const char* e : kRasterExtensions) all += std::string(" ") + e;
    fail(path, "unsupported extension '" + ext + "'; expected one of" + all);
  }
  if (opt.raster.any())
    fail(path,
         "size, height_range, region and resample apply to raster terrains (.png .tif .asc ...); "
         "expected none for a mesh file");
  if (!(std::isfinite(opt.scale) && opt.scale > 0))
    fail(path, "scale " + fmt(opt.scale) + "; expected a finite number > 0");
  if (!opt.offset.allFinite()) fail(path, "offset is not finite; expected finite x, y, z (m)");

  // before assimp: its readers recurse per node level and expand instances (scene_check.h)
  checkSceneStructure(path, ext);
  // assimp runs in a child process with CPU and memory limits (engine/isolated.h): a file that
  // makes it loop, allocate without end or crash is one line, not the run
  const IsolationLimits limits = meshImportLimits();
  Terrain t;
  try {
    t = decodeTerrain(
        runIsolated([&] { return encodeTerrain(importMesh(path, ext, opt)); }, limits));
  } catch (const IsolationFailure& e) {
    using Kind = IsolationFailure::Kind;
    if (e.kind == Kind::kInputError) throw InputError(e.what());
    const bool limit = e.kind == Kind::kMemory || e.kind == Kind::kCpu;
    fail(path,
         std::string("cannot read: the mesh reader ") + e.what() + "; expected a valid " +
             ext.substr(1) + " file" +
             (limit ? " (HAPSIM_MESH_CPU_S and HAPSIM_MESH_MEMORY_MB raise the limits)" : ""));
  }
  t.grid = detectGrid(t.ground);
  return t;
}

// ---------------------------------------------------------------------------------------------
// grids

namespace {

// sorted values grouped into clusters no wider than tol; returns the cluster count
int countClusters(std::vector<float> v, double tol) {
  std::sort(v.begin(), v.end());
  int n = 0;
  double start = 0;
  for (float x : v)
    if (n == 0 || x - start > tol) {
      ++n;
      start = x;
    }
  return n;
}

}  // namespace

std::optional<HeightGrid> detectGrid(const TriangleMesh& mesh) {
  if (mesh.vertices.size() < 4 || mesh.triangles.size() < 2) return std::nullopt;
  Eigen::AlignedBox3f box;
  for (const auto& v : mesh.vertices) box.extend(v);
  const double magnitude = std::max(
      {1.0f, box.min().head<2>().cwiseAbs().maxCoeff(), box.max().head<2>().cwiseAbs().maxCoeff()});
  const double tol = kGridRelTolerance * magnitude;

  std::vector<float> xs, ys;
  xs.reserve(mesh.vertices.size());
  ys.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) {
    xs.push_back(v.x());
    ys.push_back(v.y());
  }
  const int nx = countClusters(std::move(xs), tol);
  const int ny = countClusters(std::move(ys), tol);
  if (nx < 2 || ny < 2) return std::nullopt;
  const size_t cells = static_cast<size_t>(nx) * ny;
  if (cells > mesh.vertices.size() || mesh.triangles.size() != 2 * (cells - nx - ny + 1))
    return std::nullopt;

  HeightGrid g;
  g.nx = nx;
  g.ny = ny;
  g.origin = box.min().head<2>().cast<double>();
  g.dx = (static_cast<double>(box.max().x()) - box.min().x()) / (nx - 1);
  g.dy = (static_cast<double>(box.max().y()) - box.min().y()) / (ny - 1);
  if (g.dx < 100 * tol || g.dy < 100 * tol) return std::nullopt;

  // each vertex on a lattice point; duplicates must agree in height
  std::vector<uint32_t> cell_of(mesh.vertices.size());
  g.z.assign(cells, std::numeric_limits<float>::quiet_NaN());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    const double fx = (v.x() - g.origin.x()) / g.dx, fy = (v.y() - g.origin.y()) / g.dy;
    const long ix = std::lround(fx), iy = std::lround(fy);
    if (std::abs(v.x() - (g.origin.x() + ix * g.dx)) > tol ||
        std::abs(v.y() - (g.origin.y() + iy * g.dy)) > tol)
      return std::nullopt;
    const size_t c = static_cast<size_t>(iy) * nx + ix;
    if (std::isnan(g.z[c]))
      g.z[c] = v.z();
    else if (std::abs(g.z[c] - v.z()) > tol)
      return std::nullopt;
    cell_of[i] = static_cast<uint32_t>(c);
  }
  for (float z : g.z)
    if (std::isnan(z)) return std::nullopt;

  // each quad split along (ix,iy)-(ix+1,iy+1), each half exactly once
  std::vector<uint8_t> halves(static_cast<size_t>(nx - 1) * (ny - 1), 0);
  for (const auto& t : mesh.triangles) {
    int ix[3], iy[3];
    for (int k = 0; k < 3; ++k) {
      ix[k] = static_cast<int>(cell_of[t[k]] % nx);
      iy[k] = static_cast<int>(cell_of[t[k]] / nx);
    }
    const int i0 = std::min({ix[0], ix[1], ix[2]}), j0 = std::min({iy[0], iy[1], iy[2]});
    bool has00 = false, has11 = false, has10 = false, has01 = false;
    for (int k = 0; k < 3; ++k) {
      const int di = ix[k] - i0, dj = iy[k] - j0;
      if (di > 1 || dj > 1) return std::nullopt;
      has00 |= di == 0 && dj == 0;
      has11 |= di == 1 && dj == 1;
      has10 |= di == 1 && dj == 0;
      has01 |= di == 0 && dj == 1;
    }
    if (!has00 || !has11 || has10 == has01) return std::nullopt;
    const uint8_t bit = has10 ? 1 : 2;
    uint8_t& h = halves[static_cast<size_t>(j0) * (nx - 1) + i0];
    if (h & bit) return std::nullopt;
    h |= bit;
  }
  return g;
}

TriangleMesh gridMesh(const HeightGrid& g) {
  TriangleMesh m;
  m.vertices.reserve(g.z.size());
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix)
      m.vertices.emplace_back(static_cast<float>(g.origin.x() + ix * g.dx),
                              static_cast<float>(g.origin.y() + iy * g.dy), g.at(ix, iy));
  m.triangles.reserve(2 * static_cast<size_t>(g.nx - 1) * (g.ny - 1));
  for (int iy = 0; iy + 1 < g.ny; ++iy)
    for (int ix = 0; ix + 1 < g.nx; ++ix) {
      const auto a = static_cast<uint32_t>(iy * g.nx + ix);
      const uint32_t b = a + 1, c = a + 1 + g.nx, d = a + g.nx;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

// ---------------------------------------------------------------------------------------------
// writing

namespace {

// an aiMesh of `m`, with coordinates mapped by `axes` (hapsim -> file frame)
aiMesh* toAiMesh(const TriangleMesh& m, const std::string& name, const Eigen::Matrix3d& axes) {
  auto* out = new aiMesh();
  out->mName = aiString(name);
  out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out->mMaterialIndex = 0;
  out->mNumVertices = static_cast<unsigned>(m.vertices.size());
  out->mVertices = new aiVector3D[m.vertices.size()];
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector3f p = (axes * m.vertices[i].cast<double>()).cast<float>();
    out->mVertices[i] = aiVector3D(p.x(), p.y(), p.z());
  }
  out->mNumFaces = static_cast<unsigned>(m.triangles.size());
  out->mFaces = new aiFace[m.triangles.size()];
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    aiFace& face = out->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3]{m.triangles[f][0], m.triangles[f][1], m.triangles[f][2]};
  }
  return out;
}

aiMatrix4x4 toAi(const Mat4& m) {
  return aiMatrix4x4(static_cast<float>(m(0, 0)), static_cast<float>(m(0, 1)),
                     static_cast<float>(m(0, 2)), static_cast<float>(m(0, 3)),
                     static_cast<float>(m(1, 0)), static_cast<float>(m(1, 1)),
                     static_cast<float>(m(1, 2)), static_cast<float>(m(1, 3)),
                     static_cast<float>(m(2, 0)), static_cast<float>(m(2, 1)),
                     static_cast<float>(m(2, 2)), static_cast<float>(m(2, 3)), 0.f, 0.f, 0.f, 1.f);
}

}  // namespace

void writeTerrain(const Terrain& terrain, const std::string& path) {
  namespace fs = std::filesystem;
  const std::string ext = lower(fs::path(path).extension().string());
  struct Format {
    const char* ext;
    const char* id;
    bool named;  // keeps node names (so obstacles survive)
  };
  static constexpr Format kFormats[] = {{".ply", "plyb", false},    {".stl", "stlb", false},
                                        {".obj", "objnomtl", true}, {".dae", "collada", true},
                                        {".glb", "glb2", true},     {".gltf", "gltf2", true}};
  const Format* format = nullptr;
  for (const auto& f : kFormats)
    if (ext == f.ext) format = &f;
  if (!format)
    fail(path, "unsupported extension '" + ext +
                   "' for writing; expected .ply .stl .obj .dae "
                   ".glb .gltf");
  if (!format->named && !terrain.obstacles.empty())
    fail(path, std::to_string(terrain.obstacles.size()) + " obstacles do not fit a " +
                   ext.substr(1) + " file (one unnamed mesh); expected .glb, .gltf, .obj or .dae");

  // file frame: glTF and COLLADA (assimp writes Y_UP) are Y up, the rest Z up
  const bool y_up = formatIsYUp(ext);
  const Eigen::Matrix3d axes =
      y_up ? Eigen::Matrix3d(yUpToZUp().transpose()) : Eigen::Matrix3d::Identity();
  Mat4 to_file = Mat4::Identity();
  to_file.block<3, 3>(0, 0) = axes;

  aiScene scene;  // its destructor frees everything below
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial() };
  const size_t n = 1 + terrain.obstacles.size();
  scene.mNumMeshes = static_cast<unsigned>(n);
  scene.mMeshes = new aiMesh*[n];
  scene.mRootNode = new aiNode("terrain");
  scene.mRootNode->mNumChildren = static_cast<unsigned>(n);
  scene.mRootNode->mChildren = new aiNode*[n];
  for (size_t i = 0; i < n; ++i) {
    const bool is_ground = i == 0;
    const Obstacle* ob = is_ground ? nullptr : &terrain.obstacles[i - 1];
    // obstacles must load back as obstacles: their names keep a recognised prefix
    std::string name = is_ground ? "ground" : ob->name;
    if (ob && !isObstacleName(name)) name = "obstacle_" + name;
    // obstacles: the mesh keeps its local frame, the node carries the pose (in the file frame)
    scene.mMeshes[i] = toAiMesh(is_ground ? terrain.ground : ob->mesh, name, axes);
    auto* node = new aiNode(name);
    node->mParent = scene.mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{static_cast<unsigned>(i)};
    if (ob) node->mTransformation = toAi(to_file * ob->pose.matrix() * to_file.inverse());
    scene.mRootNode->mChildren[i] = node;
  }

  Assimp::Exporter exporter;
  if (exporter.Export(&scene, format->id, path) != aiReturn_SUCCESS)
    fail(path, "cannot write (" + oneLine(exporter.GetErrorString()) + ")");
}

}  // namespace hapsim::engine
