#pragma once
// A model as users get it: the generator file NAME.t2s plus, beside it, the AGRA index of its
// training corpus (NAME.agra.sqlite) and the corpus's global acoustic thresholds
// (NAME.thresholds.json). The embedded default model is `think2sing-small` in the models folder,
// found without flags: $THINK2SING_MODELS, then <binary>/../share/think2sing/models (installed),
// then the source tree's models/ (a build tree).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace t2s {

inline constexpr const char* kDefaultModelName = "think2sing-small";

struct ModelBundle {
  std::filesystem::path model;       // NAME.t2s (a training checkpoint works too)
  std::filesystem::path index;       // NAME.agra.sqlite, empty when absent
  std::filesystem::path thresholds;  // NAME.thresholds.json, empty when absent
  // The baselines trained on the same split, NAME-<variant>.t2s for each of kBaselineVariants
  // (`eval --baselines all`); a missing one is not listed.
  std::vector<std::pair<std::string, std::filesystem::path>> baselines;
};

// The variants `eval --baselines all` compares (model/model-config.h names), in table order.
inline const std::vector<std::string> kBaselineVariants = {"regression", "direct-flame", "lyrics-sub"};

// `spec` empty = the default model; otherwise a path to a .t2s file. The siblings are looked up by
// replacing the extension (for a run directory's checkpoint.t2s: the index is not beside it, so
// it stays empty). Throws UserError when the model file is missing, naming where it looked.
ModelBundle resolve_model(const std::string& spec);

// The default model's bundle, or nullopt when it is not installed.
std::optional<ModelBundle> find_default_model();

// The folders searched for the default model, in order (for messages and docs).
std::vector<std::filesystem::path> model_search_path();

}  // namespace t2s
