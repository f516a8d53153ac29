#include "engine/scene_check.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/input_error.h"

namespace hapsim::engine {
namespace {

// binary glTF: the header's magic "glTF", and the JSON chunk's type "JSON" (little-endian)
constexpr uint32_t kGlbMagic = 0x46546C67;
constexpr uint32_t kGlbJsonChunk = 0x4E4F534A;
constexpr size_t kGlbHeaderBytes = 20;  // glTF 2: header 12 + chunk header 8; glTF 1: 20

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

// nodes and their child edges (an instance is an edge too; repeats allowed)
struct NodeGraph {
  std::vector<std::vector<int>> children;
  std::vector<uint8_t> has_parent;
  std::vector<std::string> names;  // for messages
  int add(std::string name) {
    children.emplace_back();
    has_parent.push_back(0);
    names.push_back(std::move(name));
    return static_cast<int>(children.size()) - 1;
  }
  void link(int parent, int child) {
    children[static_cast<size_t>(parent)].push_back(child);
    has_parent[static_cast<size_t>(child)] = 1;
  }
};

// depth and expanded node count of every subtree, iteratively (the point is not to recurse);
// refuses a cycle, a depth over kMaxSceneDepth and an expansion over kMaxSceneNodes
void checkGraph(const NodeGraph& g, const std::string& path, const char* format) {
  const size_t n = g.children.size();
  std::vector<int> depth(n, 0);
  std::vector<long> size(n, 0);
  std::vector<uint8_t> state(n, 0);  // 0 unseen, 1 on the path, 2 done
  struct Frame {
    int node;
    size_t next;  // next child edge to visit
  };
  std::vector<Frame> stack;
  auto name = [&](int v) {
    const std::string& s = g.names[static_cast<size_t>(v)];
    return s.empty() ? "#" + std::to_string(v) : "'" + s + "'";
  };
  for (size_t start = 0; start < n; ++start) {
    if (state[start]) continue;
    stack.push_back({static_cast<int>(start), 0});
    state[start] = 1;
    while (!stack.empty()) {
      Frame& f = stack.back();
      const auto& kids = g.children[static_cast<size_t>(f.node)];
      if (f.next < kids.size()) {
        const int c = kids[f.next++];
        if (state[static_cast<size_t>(c)] == 1)
          fail(path, std::string(format) + " node " + name(c) +
                         " contains itself (through its children or instances); expected a "
                         "scene graph without cycles");
        if (state[static_cast<size_t>(c)] == 0) {
          state[static_cast<size_t>(c)] = 1;
          stack.push_back({c, 0});
        }
        continue;
      }
      int d = 0;
      long s = 1;
      for (int c : kids) {
        d = std::max(d, depth[static_cast<size_t>(c)]);
        s = std::min(s + size[static_cast<size_t>(c)], kMaxSceneNodes + 1);
      }
      depth[static_cast<size_t>(f.node)] = d + 1;
      size[static_cast<size_t>(f.node)] = s;
      state[static_cast<size_t>(f.node)] = 2;
      stack.pop_back();
    }
  }
  int max_depth = 0;
  long total = 0;
  for (size_t v = 0; v < n; ++v) {
    if (g.has_parent[v]) continue;
    max_depth = std::max(max_depth, depth[v]);
    total = std::min(total + size[v], kMaxSceneNodes + 1);
  }
  if (max_depth > kMaxSceneDepth)
    fail(path, std::string(format) + " scene graph " + std::to_string(max_depth) +
                   " nodes deep; expected at most " + std::to_string(kMaxSceneDepth));
  if (total > kMaxSceneNodes)
    fail(path, std::string(format) + " scene graph of more than " + std::to_string(kMaxSceneNodes) +
                   " nodes once instances are expanded; expected " + "at most " +
                   std::to_string(kMaxSceneNodes));
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void failMarkup(const std::string& path, const char* what, int depth) {
  fail(path, std::string(what) + " nested " + std::to_string(depth) + " deep; expected at most " +
                 std::to_string(kMaxMarkupDepth) + " levels");
}

// the value of attribute `key` in a start tag's text (between the name and '>'), or ""
std::string attribute(const std::string& tag, const char* key) {
  const size_t klen = std::strlen(key);
  size_t i = 0;
  while ((i = tag.find(key, i)) != std::string::npos) {
    const bool starts = i == 0 || std::isspace(static_cast<unsigned char>(tag[i - 1]));
    size_t j = i + klen;
    while (j < tag.size() && std::isspace(static_cast<unsigned char>(tag[j]))) ++j;
    if (starts && j < tag.size() && tag[j] == '=') {
      ++j;
      while (j < tag.size() && std::isspace(static_cast<unsigned char>(tag[j]))) ++j;
      if (j < tag.size() && (tag[j] == '"' || tag[j] == '\'')) {
        const size_t end = tag.find(tag[j], j + 1);
        if (end != std::string::npos) return tag.substr(j + 1, end - j - 1);
      }
      return "";
    }
    i += klen;
  }
  return "";
}

// COLLADA: <node> elements nest, <instance_node url="#id"> instances a node by id
void checkCollada(const std::string& path) {
  const std::string s = readAll(path);
  NodeGraph g;
  std::vector<uint8_t> open_is_node;  // per open element: is it a <node>
  std::vector<int> node_stack;
  std::unordered_map<std::string, int> by_id;
  std::vector<std::pair<int, std::string>> instances;  // (instancing node, target id)
  int deepest = 0;                                     // element nesting
  size_t i = 0;
  while ((i = s.find('<', i)) != std::string::npos) {
    auto skipTo = [&](const char* end) {
      const size_t e = s.find(end, i);
      i = e == std::string::npos ? s.size() : e + std::strlen(end);
    };
    if (s.compare(i, 4, "<!--") == 0) {
      skipTo("-->");
      continue;
    }
    if (s.compare(i, 9, "<![CDATA[") == 0) {
      skipTo("]]>");
      continue;
    }
    if (s.compare(i, 2, "<?") == 0) {
      skipTo("?>");
      continue;
    }
    if (s.compare(i, 2, "<!") == 0) {
      skipTo(">");
      continue;
    }
    if (s.compare(i, 2, "</") == 0) {
      if (!open_is_node.empty()) {
        if (open_is_node.back() && !node_stack.empty()) node_stack.pop_back();
        open_is_node.pop_back();
      }
      skipTo(">");
      continue;
    }
    // a start tag: its name, then attributes up to '>' (quoted values may hold '>')
    size_t j = i + 1;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j])) && s[j] != '>' &&
           s[j] != '/')
      ++j;
    std::string tag_name = s.substr(i + 1, j - i - 1);
    if (const size_t colon = tag_name.find(':'); colon != std::string::npos)
      tag_name = tag_name.substr(colon + 1);
    char quote = 0;
    size_t k = j;
    for (; k < s.size(); ++k) {
      if (quote) {
        if (s[k] == quote) quote = 0;
      } else if (s[k] == '"' || s[k] == '\'') {
        quote = s[k];
      } else if (s[k] == '>') {
        break;
      }
    }
    const std::string attrs = s.substr(j, k - j);
    const bool self_closing = k > j && s[k - 1] == '/';
    i = k == s.size() ? k : k + 1;
    if (tag_name == "node") {
      const int v = g.add(attribute(attrs, "id"));
      if (!node_stack.empty()) g.link(node_stack.back(), v);
      if (!g.names.back().empty()) by_id.emplace(g.names.back(), v);
      if (!self_closing) node_stack.push_back(v);
    } else if (tag_name == "instance_node" && !node_stack.empty()) {
      std::string url = attribute(attrs, "url");
      if (!url.empty() && url[0] == '#') url.erase(0, 1);
      instances.emplace_back(node_stack.back(), url);
    }
    if (!self_closing) {
      open_is_node.push_back(tag_name == "node");
      deepest = std::max(deepest, static_cast<int>(open_is_node.size()));
    }
  }
  for (const auto& [from, id] : instances)
    if (const auto it = by_id.find(id); it != by_id.end()) g.link(from, it->second);
  // the scene graph first: its depth is what a user can act on
  checkGraph(g, path, "COLLADA");
  if (deepest > kMaxMarkupDepth) failMarkup(path, "COLLADA XML elements", deepest);
}

// the deepest nesting of JSON arrays and objects, outside strings (stops past the limit)
void checkJsonDepth(const char* s, size_t n, const std::string& path) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < n; ++i) {
    const char c = s[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxMarkupDepth) failMarkup(path, "glTF JSON arrays and objects", depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// glTF 2 lists nodes in an array with integer children; glTF 1 in an object with string ones
void checkGltfJson(const char* s, size_t n, const std::string& path) {
  checkJsonDepth(s, n, path);
  const nlohmann::json doc = nlohmann::json::parse(s, s + n, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return;  // assimp's reader says what is wrong
  const auto nodes = doc.find("nodes");
  if (nodes == doc.end()) return;
  NodeGraph g;
  if (nodes->is_array()) {
    for (const auto& node : *nodes)
      g.add(node.is_object() && node.contains("name") && node["name"].is_string()
                ? node["name"].get<std::string>()
                : "");
    for (size_t v = 0; v < nodes->size(); ++v) {
      const auto& node = (*nodes)[v];
      if (!node.is_object() || !node.contains("children") || !node["children"].is_array()) continue;
      for (const auto& c : node["children"])
        if (c.is_number_integer() && c.get<long long>() >= 0 &&
            c.get<long long>() < static_cast<long long>(nodes->size()))
          g.link(static_cast<int>(v), static_cast<int>(c.get<long long>()));
    }
  } else if (nodes->is_object()) {
    std::unordered_map<std::string, int> index;
    for (const auto& [key, node] : nodes->items()) index.emplace(key, g.add(key));
    for (const auto& [key, node] : nodes->items()) {
      if (!node.is_object() || !node.contains("children") || !node["children"].is_array()) continue;
      for (const auto& c : node["children"])
        if (c.is_string())
          if (const auto it = index.find(c.get<std::string>()); it != index.end())
            g.link(index.at(key), it->second);
    }
  }
  checkGraph(g, path, "glTF");
}

uint32_t readU32(const std::string& b, size_t at) {
  uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[at + k]);
  return v;
}

// binary glTF: the JSON chunk only (the binary chunk after it may be large)
void checkGlb(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(kGlbHeaderBytes, '\0');
  if (!in.read(head.data(), static_cast<std::streamsize>(head.size()))) return;
  if (readU32(head, 0) != kGlbMagic) return;
  const uint32_t version = readU32(head, 4);
  const uint32_t json_bytes = readU32(head, 12);
  // glTF 2: chunk type "JSON"; glTF 1 (KHR_binary_glTF): content format 0 (JSON)
  if ((version == 2 && readU32(head, 16) != kGlbJsonChunk) || (version == 1 && readU32(head, 16)))
    return;
  if (version != 1 && version != 2) return;
  in.seekg(0, std::ios::end);
  const auto file_bytes = static_cast<uint64_t>(in.tellg());
  // assimp allocates and clears the declared length before it reads (a 1.7 GB claim in a 2 kB
  // file took 17 s and 1.7 GB to refuse)
  if (json_bytes > file_bytes - kGlbHeaderBytes)
    fail(path, "binary glTF JSON chunk of " + std::to_string(json_bytes) + " bytes in a file of " +
                   std::to_string(file_bytes) + " bytes; expected a chunk that fits the file");
  std::string json(json_bytes, '\0');
  in.seekg(kGlbHeaderBytes);
  if (!in.read(json.data(), static_cast<std::streamsize>(json.size()))) return;
  checkGltfJson(json.data(), json.size(), path);
}

// bytes of one PLY scalar type, 0 for an unknown name
int plyTypeBytes(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct PlyProperty {
  bool list = false;
  int bytes = 0;        // a scalar's bytes, or a list item's; 0: a type assimp does not know
  int count_bytes = 0;  // a list's count
  bool count_signed = false;
};

struct PlyElement {
  std::string name, count_text;
  double count = 0;
  double min_bytes = 0;  // per element: binary sizes, or 2 characters per ASCII value
  std::vector<PlyProperty> properties;
  bool hasList() const {
    return std::any_of(properties.begin(), properties.end(),
                       [](const PlyProperty& p) { return p.list; });
  }
};

[[noreturn]] void failPlyList(const std::string& path, const PlyElement& e, double instance,
                              double count, double room) {
  std::ostringstream os;
  os << std::setprecision(20) << "PLY '" << e.name << "' element " << instance << " has a list of "
     << count << " values where at most " << room
     << " fit; expected a list count that fits the file";
  fail(path, os.str());
}

// ASCII body: one line per element instance; a list's count must not exceed the values left on
// its line
void checkPlyAsciiLists(const std::string& body, const std::vector<PlyElement>& elements,
                        const std::string& path) {
  size_t at = 0;
  auto nextLine = [&](std::string_view& line) {
    while (at < body.size() && (body[at] == '\n' || body[at] == '\r')) ++at;
    if (at >= body.size()) return false;
    const size_t end = std::min(body.find('\n', at), body.size());
    line = std::string_view(body).substr(at, end - at);
    at = end;
    return true;
  };
  auto isSpace = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  for (const PlyElement& e : elements) {
    const bool lists = e.hasList();
    for (double i = 0; i < e.count; ++i) {
      std::string_view line;
      if (!nextLine(line)) return;  // a short body: assimp says so
      if (!lists) continue;
      std::vector<std::string_view> words;
      for (size_t k = 0; k < line.size();) {
        while (k < line.size() && isSpace(line[k])) ++k;
        const size_t w = k;
        while (k < line.size() && !isSpace(line[k])) ++k;
        if (k > w) words.push_back(line.substr(w, k - w));
      }
      size_t next = 0;
      for (const PlyProperty& p : e.properties) {
        if (next >= words.size()) break;
        const std::string_view word = words[next++];
        if (!p.list) continue;
        const double room = static_cast<double>(words.size() - next);
        const double count = std::strtod(std::string(word).c_str(), nullptr);
        if (!(count <= room)) failPlyList(path, e, i, count, room);
        if (count > 0) next += static_cast<size_t>(count);
      }
    }
  }
}

// binary body: a list's count must not claim more bytes than are left in the file
void checkPlyBinaryLists(const std::string& body, bool big_endian,
                         const std::vector<PlyElement>& elements, const std::string& path) {
  size_t at = 0;
  for (const PlyElement& e : elements) {
    if (!e.hasList()) {
      for (const PlyProperty& p : e.properties)
        if (p.bytes == 0) return;                        // assimp refuses the type
      at += static_cast<size_t>(e.count * e.min_bytes);  // fits: the header check came first
      continue;
    }
    for (double i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        if (p.bytes == 0 || (p.list && p.count_bytes == 0)) return;  // assimp refuses the type
        if (!p.list) {
          at += static_cast<size_t>(p.bytes);
          continue;
        }
        if (at + static_cast<size_t>(p.count_bytes) > body.size()) return;  // short: assimp says
        uint64_t raw = 0;
        for (int k = 0; k < p.count_bytes; ++k) {
          const int shift = 8 * (big_endian ? p.count_bytes - 1 - k : k);
          raw |= static_cast<uint64_t>(static_cast<unsigned char>(body[at + k])) << shift;
        }
        at += static_cast<size_t>(p.count_bytes);
        double count = static_cast<double>(raw);
        if (p.count_signed && (raw >> (8 * p.count_bytes - 1)) != 0)
          count -= std::ldexp(1.0, 8 * p.count_bytes);
        const double room =
            at >= body.size() ? 0.0 : static_cast<double>(body.size() - at) / p.bytes;
        if (!(count >= 0 && count <= room)) failPlyList(path, e, i, count, std::floor(room));
        at += static_cast<size_t>(count) * static_cast<size_t>(p.bytes);
      }
      if (at > body.size()) return;
    }
  }
}

// PLY: the header, "ply" up to "end_header", must be complete; the element counts must fit the
// file, since assimp reserves count x size for each element before reading any (a header claiming
// 10^99 vertices took 89 s and 11 GB to refuse); and so must every list's count, since assimp
// reserves it and then reads that many values past the end of the file one at a time (a 150-byte
// file with a face of 5 x 10^8 indices took 50 s and 2 GB)
void checkPly(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) return;  // assimp refuses it
  std::vector<PlyElement> elements;
  bool binary = false, big_endian = false, ended = false;
  while (!ended && std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "end_header") {
      ended = true;
    } else if (key == "format") {
      std::string f;
      words >> f;
      binary = f.rfind("binary", 0) == 0;
      big_endian = f == "binary_big_endian";
    } else if (key == "element") {
      PlyElement e;
      words >> e.name >> e.count_text;
      for (char c : e.count_text)
        e.count = std::isdigit(static_cast<unsigned char>(c)) ? 10 * e.count + (c - '0') : e.count;
      elements.push_back(e);
    } else if (key == "property" && !elements.empty()) {
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        p.list = true;
        words >> type;  // the count's type: a list holds at least its count
        p.count_bytes = plyTypeBytes(type);
        p.count_signed = type == "char" || type == "int8" || type == "short" || type == "int16" ||
                         type == "int" || type == "int32";
        std::string item;
        words >> item;
        p.bytes = plyTypeBytes(item);
      } else {
        p.bytes = plyTypeBytes(type);
      }
      elements.back().min_bytes += binary ? std::max(1, p.list ? p.count_bytes : p.bytes) : 2;
      elements.back().properties.push_back(p);
    }
  }
  if (!ended) fail(path, "PLY header has no end_header line; expected a complete header");
  const auto body_start = static_cast<double>(in.tellg());
  in.seekg(0, std::ios::end);
  const double body = static_cast<double>(in.tellg()) - body_start;
  double need = 0;
  for (const PlyElement& e : elements) {
    need += e.count * e.min_bytes;
    if (need > body) {
      const std::string count =
          e.count_text.size() > 20 ? e.count_text.substr(0, 20) + "..." : e.count_text;
      std::ostringstream os;
      os << "PLY header declares " << count << " '" << e.name << "' elements (at least " << need
         << " bytes of data) but the file has " << body
         << " bytes after its header; expected counts that fit the file";
      fail(path, os.str());
    }
  }
  if (std::none_of(elements.begin(), elements.end(),
                   [](const PlyElement& e) { return e.hasList(); }))
    return;
  std::string data(static_cast<size_t>(body), '\0');
  in.seekg(static_cast<std::streamoff>(body_start));
  if (!in.read(data.data(), static_cast<std::streamsize>(data.size()))) return;
  if (binary)
    checkPlyBinaryLists(data, big_endian, elements, path);
  else
    checkPlyAsciiLists(data, elements, path);
}

}  // namespace

void checkSceneStructure(const std::string& path, const std::string& ext) {
  if (ext == ".ply") {
    checkPly(path);
  } else if (ext == ".dae") {
    checkCollada(path);
  } else if (ext == ".gltf") {
    const std::string s = readAll(path);
    checkGltfJson(s.data(), s.size(), path);
  } else if (ext == ".glb") {
    checkGlb(path);
  }
}

}  // namespace hapsim::engine
