#pragma once
// Configuration of the Think2Sing generator (paper §Subtitle-guided Proxy-based Motion Generator):
// sizes of every block, the ablation variant and the diffusion schedule. Plain data, no libtorch,
// stored as JSON inside checkpoints.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace t2s {

// Ablation variants of the paper (Table "Ablation studies on motion subtitles & intensity proxy").
enum class ModelVariant {
  kFull,         // GT/generated motion subtitles, intensity proxy + Intensity2Motion
  kDirectFlame,  // same backbone predicts neck, expression and jaw directly (no intensity proxy)
  kLyricsSub,    // the subtitle text of every region is replaced by the lyric line
  kNoSub,        // no subtitles at all (mappers see f_r = 0)
  // The paper's regression baseline in the style of FaceFormer (no diffusion, no subtitles): the same
  // audio encoder + transformer backbone regresses [neck, expression, jaw] in one pass (its motion
  // input is zero and its timestep 0); trained with the same reconstruction/velocity/acceleration
  // losses. Not FaceFormer itself: no autoregressive decoder, no periodic positional encoding.
  kRegression,
};
std::string variant_name(ModelVariant v);       // "full", "direct-flame", "lyrics-sub", "no-sub", "regression"
ModelVariant parse_variant(const std::string& name);  // throws UserError for an unknown name

inline constexpr int kAudioChannels = 84;  // 80 log-mel + log f0 + voicing + loudness + onset
inline constexpr int kBeatChannels = 6;    // cos/sin of the beat phase at 1, 1/2 and 1/4 the beat rate (arch 3)
inline constexpr int kInputChannels = kAudioChannels + kBeatChannels;  // the stride of audio_channels()
inline constexpr int kNeckDims = 3;
inline constexpr int kIntensityDims = 42;  // eyebrows 10 + eyes 12 + mouth 20 (arch 1: unsigned dL per landmark)
inline constexpr int kSignedIntensityDims = 84;  // eyebrows 20 + eyes 24 + mouth 40 (arch 2: signed x, y per landmark)

struct ModelConfig {
  std::string preset = "small";
  ModelVariant variant = ModelVariant::kFull;
  int num_expressions = 0;  // E of the head model
  std::string head_model = "t2s-head-v1";
  int d_model = 128;        // D, the shared latent width
  int heads = 4;
  int ff_mult = 4;
  int audio_layers = 2;     // audio encoder transformer layers
  int init_layers = 2;      // Audio-driven Motion Initializer layers
  int mapper_layers = 2;    // Semantic Modulation layers per Component Mapper
  int text_dim = 64;        // subtitle text encoder width (projected to D)
  int text_layers = 1;
  int text_max_tokens = 16;
  int hash_buckets = 64;    // buckets for words outside the vocabulary
  int vocab_words = 0;      // filled from the tokenizer
  int max_relative = 256;   // learnable relative PE(i - tau_start) covers offsets [0, max_relative)
  int i2m_dim = 128;        // Intensity2Motion width
  int i2m_layers = 2;
  int diffusion_steps = 1000;  // T of the forward process
  double beta_start = 1e-4;    // linear schedule beta_t (DDPM)
  double beta_end = 0.02;
  double subtitle_dropout = 0.1;  // classifier-free guidance: drop all subtitles of a window
  // The architecture generation. 1: the first release (unsigned per-window min/max proxy, Intensity2Motion
  // given the window range, all-or-nothing subtitle dropout with f_r = 0). 2 (new trainings): the signed
  // proxy with a fixed scale (intensity/motion-intensity.h), Intensity2Motion on the intensities alone
  // and also trained on the denoiser's predictions, per-region reconstruction balance, per-region
  // dropout to a learned null embedding, start- and end-relative subtitle positions, mean+max pooled
  // subtitle text, per-region guidance. 3 (new trainings): arch 2 plus the beat phase of the mix's
  // tracked beats as 6 more audio channels (model/model-inputs.h), so that a sway can keep time.
  // Absent in a checkpoint header = 1.
  int arch = 3;
  double region_dropout = 0.15;  // arch 2: each region's subtitles also dropped alone with this probability
  // Pretrained TorchScript encoders (train --audio-encoder / --text-encoder): the output width C of
  // the plugged module, mapped to D by a trainable Linear; 0 = the built-in encoder. The modules'
  // bytes are stored in the checkpoint (docs/TRAINING.md).
  int audio_encoder_dim = 0;
  int text_encoder_dim = 0;

  // Intensity channels of x0: 42 (arch 1) or 84 (arch 2); per face region (0 eyebrows, 1 eyes, 2 mouth).
  int intensity_dims() const { return arch >= 2 ? kSignedIntensityDims : kIntensityDims; }
  // Audio channels the model reads per frame, the first ones of audio_channels(): 84, arch 3: 90.
  int audio_channels() const { return arch >= 3 ? kInputChannels : kAudioChannels; }
  int region_intensity_dims(int region) const;
  // Width of x0: neck 3 + intensities (full, lyrics-sub, no-sub) or neck 3 + E + jaw 3 (direct-flame, regression).
  int x_dim() const;
  // Output width of one region mapper (neck 3, eyebrows 10, eyes 12, mouth 20; direct-flame: E + 3 for faces).
  int mapper_out(int region) const;
  bool uses_subtitles() const { return variant != ModelVariant::kNoSub && variant != ModelVariant::kRegression; }
  bool uses_intensity() const { return variant != ModelVariant::kDirectFlame && variant != ModelVariant::kRegression; }
  bool uses_diffusion() const { return variant != ModelVariant::kRegression; }
};

// Presets: "small" (CPU default, <= 8 M parameters) and "paper" (~22 M). Throws UserError otherwise.
ModelConfig model_preset(const std::string& preset, ModelVariant variant, int num_expressions);

nlohmann::json model_config_json(const ModelConfig& c);
ModelConfig model_config_from_json(const nlohmann::json& j);  // throws UserError on a malformed object

}  // namespace t2s
