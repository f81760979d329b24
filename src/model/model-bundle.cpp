#include "think2sing/model/model-bundle.h"

#include <unistd.h>

#include <cstdlib>

#include "think2sing/core/error.h"

namespace t2s {
namespace fs = std::filesystem;

std::vector<fs::path> model_search_path() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("THINK2SING_MODELS"); env && *env) dirs.emplace_back(env);
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) dirs.push_back(fs::path(std::string(exe, static_cast<std::size_t>(n))).parent_path().parent_path() /
                            "share" / "think2sing" / "models");
  dirs.push_back(fs::path(THINK2SING_SOURCE_DIR) / "models");
  return dirs;
}

namespace {
ModelBundle with_siblings(fs::path model) {
  ModelBundle b;
  b.model = std::move(model);
  auto sibling = [&](const char* suffix) {
    fs::path p = b.model;
    p.replace_extension(suffix);
    return fs::is_regular_file(p) ? p : fs::path();
  };
  b.index = sibling(".agra.sqlite");
  b.thresholds = sibling(".thresholds.json");
  for (const std::string& variant : kBaselineVariants) {
    const fs::path p = b.model.parent_path() / (b.model.stem().string() + "-" + variant + ".t2s");
    if (fs::is_regular_file(p)) b.baselines.emplace_back(variant, p);
  }
  return b;
}
}  // namespace

std::optional<ModelBundle> find_default_model() {
  for (const fs::path& dir : model_search_path()) {
    const fs::path p = dir / (std::string(kDefaultModelName) + ".t2s");
    if (fs::is_regular_file(p)) return with_siblings(p);
  }
  return std::nullopt;
}

ModelBundle resolve_model(const std::string& spec) {
  if (!spec.empty()) {
    if (!fs::is_regular_file(spec)) throw InputError(spec, "no such model file");
    return with_siblings(spec);
  }
  if (auto b = find_default_model()) return *b;
  std::string looked;
  for (const fs::path& dir : model_search_path()) looked += "\n  " + (dir / kDefaultModelName).string() + ".t2s";
  throw UserError("the default model is not installed; looked in:" + looked +
                  "\n(rebuild it with `make model`, or pass --model PATH.t2s)");
}

}  // namespace t2s
