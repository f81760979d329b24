#pragma once
// A second opinion on a glTF binary from tinygltf (Debian's libtinygltf-dev): the whole document
// parsed — buffers, bufferViews, accessors, meshes, nodes, animations — with their references and
// byte ranges checked. Images are not decoded and nothing outside the file is read.
#include <string>

namespace t2s {

// Empty when tinygltf reads `glb` (the whole file's bytes) without error; else its message.
std::string gltf_problem(const std::string& glb);

}  // namespace t2s
