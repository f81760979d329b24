#include "gltf-check.h"

// tinygltf's implementation, in this one translation unit: no image codecs (images stay bytes),
// no file system (a .glb holds everything), nlohmann-json from the system.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <limits>

namespace t2s {
namespace {

bool keep_image_bytes(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                      void*) {
  return true;
}

bool no_file(const std::string&, void*) { return false; }
std::string no_path(const std::string& p, void*) { return p; }
bool no_read(std::vector<unsigned char>*, std::string* err, const std::string& path, void*) {
  if (err) *err = "'" + path + "' is outside the file: a .glb must hold all its data";
  return false;
}
bool no_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

}  // namespace

std::string gltf_problem(const std::string& glb) {
  if (glb.size() > std::numeric_limits<unsigned int>::max()) return "the file is too large";
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image_bytes, nullptr);
  loader.SetFsCallbacks({no_file, no_path, no_read, no_write, nullptr});
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(glb.data()),
                                              static_cast<unsigned int>(glb.size()), "");
  if (ok) return "";
  while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
  return err.empty() ? "tinygltf cannot read it" : err;
}

}  // namespace t2s
