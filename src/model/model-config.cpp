#include "think2sing/model/model-config.h"

#include <cstdint>
#include <optional>

#include "think2sing/core/error.h"
#include "think2sing/io/json-integer.h"

namespace t2s {

std::string variant_name(ModelVariant v) {
  switch (v) {
    case ModelVariant::kFull: return "full";
    case ModelVariant::kDirectFlame: return "direct-flame";
    case ModelVariant::kLyricsSub: return "lyrics-sub";
    case ModelVariant::kNoSub: return "no-sub";
    case ModelVariant::kRegression: return "regression";
  }
  return "full";
}

ModelVariant parse_variant(const std::string& name) {
  for (ModelVariant v : {ModelVariant::kFull, ModelVariant::kDirectFlame, ModelVariant::kLyricsSub, ModelVariant::kNoSub, ModelVariant::kRegression})
    if (variant_name(v) == name) return v;
  throw UserError("unknown model variant '" + name + "' (full, direct-flame, lyrics-sub, no-sub, regression)");
}

int ModelConfig::x_dim() const { return uses_intensity() ? kNeckDims + intensity_dims() : kNeckDims + num_expressions + 3; }

int ModelConfig::region_intensity_dims(int region) const {
  static constexpr int kLandmarks[3] = {10, 12, 20};  // eyebrows, eyes, mouth
  return kLandmarks[region] * (arch >= 2 ? 2 : 1);
}

int ModelConfig::mapper_out(int region) const {
  // region order of the mappers: 0 eyebrows, 1 eyes, 2 mouth, 3 neck (subtitles/motion-subtitle.h Region)
  if (region == 3) return kNeckDims;
  return uses_intensity() ? region_intensity_dims(region) : num_expressions + 3;
}

ModelConfig model_preset(const std::string& preset, ModelVariant variant, int num_expressions) {
  ModelConfig c;
  c.preset = preset;
  c.variant = variant;
  c.num_expressions = num_expressions;
  if (preset == "small") return c;
  if (preset == "paper") {
    c.d_model = 384;
    c.heads = 6;
    c.audio_layers = 3;
    c.init_layers = 3;
    c.mapper_layers = 2;
    c.text_dim = 256;
    c.text_layers = 2;
    c.i2m_dim = 256;
    c.i2m_layers = 2;
    return c;
  }
  throw UserError("unknown model preset '" + preset + "' (small, paper)");
}

nlohmann::json model_config_json(const ModelConfig& c) {
  nlohmann::json j = {{"preset", c.preset}, {"variant", variant_name(c.variant)}, {"num_expressions", c.num_expressions},
          {"head_model", c.head_model}, {"d_model", c.d_model}, {"heads", c.heads}, {"ff_mult", c.ff_mult},
          {"audio_layers", c.audio_layers}, {"init_layers", c.init_layers}, {"mapper_layers", c.mapper_layers},
          {"text_dim", c.text_dim}, {"text_layers", c.text_layers}, {"text_max_tokens", c.text_max_tokens},
          {"hash_buckets", c.hash_buckets}, {"vocab_words", c.vocab_words}, {"max_relative", c.max_relative},
          {"i2m_dim", c.i2m_dim}, {"i2m_layers", c.i2m_layers}, {"diffusion_steps", c.diffusion_steps},
          {"beta_start", c.beta_start}, {"beta_end", c.beta_end}, {"subtitle_dropout", c.subtitle_dropout}};
  // only when plugged, so that the header of a built-in-encoder checkpoint is unchanged
  if (c.audio_encoder_dim > 0) j["audio_encoder_dim"] = c.audio_encoder_dim;
  if (c.text_encoder_dim > 0) j["text_encoder_dim"] = c.text_encoder_dim;
  if (c.arch >= 2) {  // absent = arch 1, so that the header of a first-release checkpoint is unchanged
    j["arch"] = c.arch;
    j["region_dropout"] = c.region_dropout;
  }
  return j;
}

namespace {
// An integer member in int range; a checkpoint header is untrusted input.
int int_field(const nlohmann::json& j, const char* key, std::optional<int> fallback = std::nullopt) {
  if (fallback && !j.contains(key)) return *fallback;
  const auto& v = j.at(key);
  if (!v.is_number_integer()) throw UserError(std::string("model config: '") + key + "' must be an integer, got " + v.dump());
  if (auto x = json_integer<int>(v)) return *x;
  throw UserError(std::string("model config: '") + key + "' is out of range: " + v.dump());
}
}  // namespace

ModelConfig model_config_from_json(const nlohmann::json& j) {
  try {
    ModelConfig c;
    c.preset = j.at("preset").get<std::string>();
    c.variant = parse_variant(j.at("variant").get<std::string>());
    c.num_expressions = int_field(j, "num_expressions");
    c.head_model = j.at("head_model").get<std::string>();
    c.d_model = int_field(j, "d_model");
    c.heads = int_field(j, "heads");
    c.ff_mult = int_field(j, "ff_mult");
    c.audio_layers = int_field(j, "audio_layers");
    c.init_layers = int_field(j, "init_layers");
    c.mapper_layers = int_field(j, "mapper_layers");
    c.text_dim = int_field(j, "text_dim");
    c.text_layers = int_field(j, "text_layers");
    c.text_max_tokens = int_field(j, "text_max_tokens");
    c.hash_buckets = int_field(j, "hash_buckets");
    c.vocab_words = int_field(j, "vocab_words");
    c.max_relative = int_field(j, "max_relative");
    c.i2m_dim = int_field(j, "i2m_dim");
    c.i2m_layers = int_field(j, "i2m_layers");
    c.diffusion_steps = int_field(j, "diffusion_steps");
    c.beta_start = j.at("beta_start").get<double>();
    c.beta_end = j.at("beta_end").get<double>();
    c.subtitle_dropout = j.at("subtitle_dropout").get<double>();
    c.audio_encoder_dim = int_field(j, "audio_encoder_dim", 0);
    c.text_encoder_dim = int_field(j, "text_encoder_dim", 0);
    c.arch = int_field(j, "arch", 1);
    c.region_dropout = j.value("region_dropout", 0.0);
    if (c.arch < 1 || c.arch > 3) throw UserError("model config: arch " + std::to_string(c.arch) + " is not 1, 2 or 3 (a newer think2sing?)");
    if (!(c.region_dropout >= 0.0 && c.region_dropout < 1.0)) throw UserError("model config: region_dropout must be in [0, 1)");
    if (c.d_model <= 0 || c.heads <= 0 || c.d_model % c.heads != 0 || c.diffusion_steps < 1 || c.num_expressions <= 0)
      throw UserError("model config: inconsistent sizes");
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw UserError(std::string("model config: ") + e.what());
  }
}

}  // namespace t2s
