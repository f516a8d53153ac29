#pragma once
// Checks a mesh file's scene graph before assimp reads it. assimp's COLLADA and glTF readers and
// its post-processing recurse once per node level, and expand a node instanced from several
// places (COLLADA <instance_node>, a glTF node listed as the child of several nodes) into a copy
// per place: a file 10,000 levels deep overflows the stack, one that instances itself recurses
// forever, and 30 levels of doubled children make 2^30 nodes. The checks read the file's own
// structure (XML elements, the glTF JSON) without assimp, so a bad file is refused before it can
// do any of that. OBJ and STL have no nesting and are not read here; of a PLY file the header is
// read, since assimp's PLY reader loops forever on a header without its end_header line.

#include <string>

namespace hapsim::engine {

/// Scene graphs deeper than this (nodes from the root, instances followed) are refused.
inline constexpr int kMaxSceneDepth = 1000;
/// Scene graphs with more nodes than this once every instance is expanded are refused.
inline constexpr long kMaxSceneNodes = 1'000'000;
/// XML elements or JSON arrays/objects nested deeper than this are refused (the readers recurse
/// per level too).
inline constexpr int kMaxMarkupDepth = kMaxSceneDepth + 24;

/// Throws InputError (one line naming `path`) when a PLY file's header has no end_header line or
/// declares more elements than the file has bytes for (assimp reserves the claim), a
/// binary glTF's JSON chunk claims more bytes than the file has (assimp allocates the claim), or
/// when the COLLADA (.dae), glTF (.gltf) or binary glTF (.glb) file at `path` nests deeper than
/// kMaxSceneDepth nodes or kMaxMarkupDepth markup levels, has more than kMaxSceneNodes expanded
/// nodes, or instances a node inside itself. `ext` is the lowercase extension with its dot; other
/// extensions pass. A file the check cannot make sense of passes too: assimp's reader then reports
/// it.
void checkSceneStructure(const std::string& path, const std::string& ext);

}  // namespace hapsim::engine
