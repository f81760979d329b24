#include "think2sing/model/model-bundle.h"

#include "think2sing/core/data-path.h"
#include "think2sing/core/error.h"

namespace t2s {
namespace fs = std::filesystem;

std::vector<fs::path> model_search_path() { return data_search_path("THINK2SING_MODELS", "models", "models"); }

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
