#pragma once
// The Think2Sing generator network in libtorch (paper §Subtitle-guided Proxy-based Motion
// Generator). Internal header: it includes torch, so only model/ and train/ sources and their
// tests include it; the public API is model/generator.h and train/trainer.h.
#include <torch/torch.h>

#include <array>
#include <string>
#include <vector>

#include "think2sing/model/model-config.h"
#include "think2sing/model/model-inputs.h"
#include "think2sing/model/subtitle-tokenizer.h"
#include "script-encoder.h"

namespace t2s::model {

// Encoder layer stack (self-attention + FFN, pre-norm) used by several blocks.
torch::nn::TransformerEncoder make_encoder(int d_model, int heads, int ff_mult, int layers);

// Fixed sinusoidal table [length, dim] (frames / diffusion steps).
torch::Tensor sinusoidal_table(int64_t length, int64_t dim);

// Audio encoder: frame features -> convolution + transformer at the motion frame rate; or, when
// `plugged` (config.audio_encoder_dim > 0), the frozen TorchScript module + a Linear(C -> D) adapter.
class AudioEncoderImpl : public torch::nn::Module {
 public:
  explicit AudioEncoderImpl(const ModelConfig& c, ScriptEncoder plugged = {});
  // audio: [B, L, 84] -> [B, L, D]
  torch::Tensor forward(const torch::Tensor& audio);
  const ScriptEncoder& plugged() const { return script_; }

 private:
  static constexpr int64_t kKernel = 5;
  torch::nn::Linear conv1_{nullptr}, conv2_{nullptr};
  torch::nn::TransformerEncoder encoder_{nullptr};
  ScriptEncoder script_;
  torch::nn::Linear adapter_{nullptr};
};
TORCH_MODULE(AudioEncoder);

// Audio-driven Motion Initializer: audio features + noisy x_t + diffusion-step embedding -> z.
class MotionInitializerImpl : public torch::nn::Module {
 public:
  explicit MotionInitializerImpl(const ModelConfig& c);
  // audio_feat: [B, L, D], x_t: [B, L, X], t: [B] (int64, 0..T-1) -> z: [B, L, D]
  torch::Tensor forward(const torch::Tensor& audio_feat, const torch::Tensor& x_t, const torch::Tensor& t);
  // The output projection, whose parameters every loss term shares (adaptive loss weights).
  torch::nn::Linear& output() { return out_; }

 private:
  int steps_;
  torch::nn::Linear x_in_{nullptr}, t_mlp1_{nullptr}, t_mlp2_{nullptr}, out_{nullptr};
  torch::nn::TransformerEncoder encoder_{nullptr};
  torch::Tensor step_table_, frame_table_;
};
TORCH_MODULE(MotionInitializer);

// Subtitle text encoder (CLIP in the paper): token ids -> small transformer -> Linear to D; or, when
// `plugged` (config.text_encoder_dim > 0), the frozen TorchScript module + a Linear(C -> D) adapter.
class TextEncoderImpl : public torch::nn::Module {
 public:
  TextEncoderImpl(const ModelConfig& c, int num_ids, ScriptEncoder plugged = {});
  // tokens: [N, K] int64 (0 = pad) -> emb: [N, D]. Arch 2 pools the token features by mean and max
  // (concatenated), so that one intensity word among several is not averaged away.
  torch::Tensor forward(const torch::Tensor& tokens);
  const ScriptEncoder& plugged() const { return script_; }

 private:
  bool max_pool_ = false;
  torch::nn::Embedding embed_{nullptr}, pos_{nullptr};
  torch::nn::TransformerEncoder encoder_{nullptr};
  torch::nn::Linear project_{nullptr};
  ScriptEncoder script_;
  torch::nn::Linear adapter_{nullptr};
};
TORCH_MODULE(TextEncoder);

// Where subtitles lie in a batch of windows, for one region: the index of the subtitle (into the
// batch's table of unique descriptions) covering each frame, -1 outside, and the frame offset
// i - tau_start. Built on the CPU by the data side.
struct RegionLayout {
  torch::Tensor index;      // [B, L] int64, -1 = no subtitle
  torch::Tensor offset;     // [B, L] int64, i - tau_start (0 outside)
  torch::Tensor remaining;  // [B, L] int64, tau_end - 1 - i (0 outside)
};

// Time-aligned subtitle features f_r: emb repeated over the interval + learnable PE(i - tau_start)
// (arch 2: + a second learnable PE(tau_end - 1 - i), so the mapper knows where an event ends too).
// Arch 2 also holds a learned null embedding per region: the features of a region whose subtitles
// were dropped (classifier-free guidance), which differ from f_r = 0, "no event here".
class SubtitleFeaturesImpl : public torch::nn::Module {
 public:
  explicit SubtitleFeaturesImpl(const ModelConfig& c);
  // emb: [N, D] (N may be 0), layout [B, L] -> f_r: [B, L, D] (zero outside subtitles), mask: [B, L] bool
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& emb, const RegionLayout& layout);
  // The null embedding of `region` (arch 2): [D]; undefined for arch 1.
  torch::Tensor null_embedding(int region) const { return null_.defined() ? null_[region] : torch::Tensor(); }

 private:
  int max_relative_;
  torch::nn::Embedding pe_{nullptr}, end_pe_{nullptr};
  torch::Tensor null_;  // [4, D]
};
TORCH_MODULE(SubtitleFeatures);

// Semantic Modulation layer: Semantic Alignment (masked temporal attention + channel attention)
// and Semantic Injection (AdaLN, zero-initialised so that the layer is the identity at init).
class SemanticModulationImpl : public torch::nn::Module {
 public:
  explicit SemanticModulationImpl(int d_model);
  // z: [B, L, D], f: [B, L, D], mask: [B, L] bool -> z_out: [B, L, D]
  torch::Tensor forward(const torch::Tensor& z, const torch::Tensor& f, const torch::Tensor& mask);
  // f~ = A_T V_T + V_C A_C^T: [B, L, D] (exposed for tests)
  torch::Tensor align(const torch::Tensor& z, const torch::Tensor& f, const torch::Tensor& mask);

 private:
  int d_;
  torch::nn::Linear tq_{nullptr}, tk_{nullptr}, tv_{nullptr}, cq_{nullptr}, ck_{nullptr}, cv_{nullptr};
  torch::nn::LayerNorm norm_{nullptr};
  torch::nn::Linear ada_{nullptr};  // f_r -> [gamma, beta], zero-initialised
};
TORCH_MODULE(SemanticModulation);

// Component Mapper: Semantic Modulation stack + output head for one region.
class ComponentMapperImpl : public torch::nn::Module {
 public:
  ComponentMapperImpl(int d_model, int layers, int out_dim);
  // z: [B, L, D], f: [B, L, D], mask: [B, L] -> [B, L, out_dim]
  torch::Tensor forward(torch::Tensor z, const torch::Tensor& f, const torch::Tensor& mask);

 private:
  torch::nn::ModuleList layers_{nullptr};
  torch::nn::LayerNorm norm_{nullptr};
  torch::nn::Linear head_{nullptr};
};
TORCH_MODULE(ComponentMapper);

// Intensity2Motion f_phi: intensities -> expression E + jaw 3. Arch 1 is also given the window's
// min/max of dL (its intensities are normalised per window); arch 2's intensities carry their
// magnitude (a fixed scale), so it takes them alone, as in the paper.
class Intensity2MotionImpl : public torch::nn::Module {
 public:
  explicit Intensity2MotionImpl(const ModelConfig& c);
  // arch 1: intensity [B, L, 42] in [-1, 1], range [B, 84] (min 42, max 42; centimetres) -> [B, L, E + 3]
  // arch 2: intensity [B, L, 84] (signed, fixed scale), range undefined -> [B, L, E + 3]
  torch::Tensor forward(const torch::Tensor& intensity, const torch::Tensor& range = {});

 private:
  bool with_range_ = true;
  torch::nn::Linear in_{nullptr}, out_{nullptr};
  torch::nn::TransformerEncoder encoder_{nullptr};
  torch::Tensor frame_table_;
};
TORCH_MODULE(Intensity2Motion);

// Conditions of one batch of windows.
struct Conditions {
  torch::Tensor audio;                  // [B, L, 84] normalised frame features
  torch::Tensor tokens;                 // [N, K] unique subtitle descriptions of the batch
  std::array<RegionLayout, 4> layout;   // per Region (eyebrows, eyes, mouth, neck)
  torch::Tensor keep;                   // [B, 4] bool per Region: false = that region's subtitles dropped
                                        // (classifier-free guidance; arch 2: null embedding)
};

// The same conditions on `device` (make_conditions builds them on the CPU).
Conditions to_device(const Conditions& cond, const torch::Device& device);

// Builds the conditions of a batch: audio [B, L, 84] (normalised), the subtitles of each window
// (variant lyrics-sub: the lyric lines, given here as subtitles), unique descriptions tokenised once
// (the text encoder runs once per unique description of the batch). keep = all true.
Conditions make_conditions(torch::Tensor audio, const std::vector<std::vector<WindowSubtitle>>& windows,
                           const SubtitleTokenizer& tokenizer, const ModelConfig& c);

// The denoiser: predicts x0 from x_t. Regions follow subtitles/motion-subtitle.h Region order.
class Think2SingNetImpl : public torch::nn::Module {
 public:
  Think2SingNetImpl(const ModelConfig& c, int num_ids, const PluggedEncoders& plugged = {});
  // x_t: [B, L, X], t: [B] -> x0_hat: [B, L, X] (X = config.x_dim(): [neck 3, brows 10, eyes 12, mouth 20])
  torch::Tensor forward(const torch::Tensor& x_t, const torch::Tensor& t, const Conditions& cond);
  // The subtitle side of the conditions — per region f_r [B, L, D] and mask M_r [B, L] — which does
  // not depend on x_t or t, so sampling computes it once for all DDIM steps.
  struct SubtitleContext {
    std::array<torch::Tensor, 4> features, masks;
  };
  // `one_by_one` encodes each description alone, so that its embedding does not depend on the other
  // descriptions of the batch (a matrix product's rows can differ in the last bits with the rows
  // beside them): sampling uses it, so that an edit leaves the windows it does not reach unchanged.
  SubtitleContext subtitle_context(const Conditions& cond, bool one_by_one = false);
  // forward() with the audio encoder output audio_feat [B, L, D] and the subtitle context precomputed.
  torch::Tensor denoise(const torch::Tensor& audio_feat, const torch::Tensor& x_t, const torch::Tensor& t,
                        const SubtitleContext& subtitles);

  const ModelConfig& config() const { return config_; }
  AudioEncoder audio_encoder{nullptr};
  MotionInitializer initializer{nullptr};
  TextEncoder text_encoder{nullptr};
  SubtitleFeatures subtitle_features{nullptr};
  std::array<ComponentMapper, 4> mappers{nullptr, nullptr, nullptr, nullptr};

 private:
  ModelConfig config_;
};
TORCH_MODULE(Think2SingNet);

// The full generator: denoiser + Intensity2Motion (none for direct-flame).
class GeneratorNetImpl : public torch::nn::Module {
 public:
  GeneratorNetImpl(const ModelConfig& c, int num_ids, const PluggedEncoders& plugged = {});
  Think2SingNet denoiser{nullptr};
  Intensity2Motion i2m{nullptr};
  // The plugged TorchScript encoders (written into checkpoints beside the weights).
  PluggedEncoders plugged() const;
};
TORCH_MODULE(GeneratorNet);

// Moves the network and its plugged encoders to `device` (a no-op call is skipped on the CPU).
void move_to(GeneratorNet& net, const torch::Device& device);

// Linear beta schedule of the forward process q(x_t | x_{t-1}) = N(sqrt(1 - beta_t) x_{t-1}, beta_t I),
// beta_t = beta_start + (beta_end - beta_start) t / (T - 1) for t = 0..T-1 (DDPM's 1e-4 .. 0.02).
struct DiffusionSchedule {
  explicit DiffusionSchedule(const ModelConfig& c);
  torch::Tensor betas;           // [T] float64
  torch::Tensor alphas_cumprod;  // [T] float64, abar_t = prod_{s<=t} (1 - beta_s)
  int steps() const { return static_cast<int>(betas.size(0)); }
  // x_t = sqrt(abar_t) x0 + sqrt(1 - abar_t) noise; x0, noise: [B, L, X], t: [B]
  torch::Tensor q_sample(const torch::Tensor& x0, const torch::Tensor& t, const torch::Tensor& noise) const;
};

// The DDIM timesteps for `steps` sampling steps: evenly spaced, descending, starting at T - 1.
std::vector<int64_t> ddim_timesteps(int diffusion_steps, int steps);

// One deterministic DDIM step (eta = 0) from diffusion step t to t_prev < t given the x0 prediction:
// x_{t_prev} = sqrt(abar_prev) x0 + sqrt(1 - abar_prev) eps, eps = (x_t - sqrt(abar) x0) / sqrt(1 - abar).
torch::Tensor ddim_step(const DiffusionSchedule& schedule, const torch::Tensor& x_t, const torch::Tensor& x0, int64_t t,
                        int64_t t_prev);

// Guidance weight per channel of x0 [X] from one weight per Region (eyebrows, eyes, mouth, neck): the
// neck's channels get the neck's, each face region's intensities its own; direct-flame's shared face
// channels get the largest face weight.
torch::Tensor guidance_weights(const ModelConfig& c, const std::array<double, 4>& region_guidance);

// The conditions of a batch of B windows made ready for sampling: the audio encoder's output and
// the subtitle context, computed once for every DDIM step; with classifier-free guidance (any
// region's w != 1, a model with subtitles) rows 0..B-1 are conditional and B..2B-1 have every
// region dropped, so both passes run as one batch of 2B.
struct GuidedConditions {
  torch::Tensor audio_feat;                     // [B or 2B, L, D]
  Think2SingNetImpl::SubtitleContext subtitles;  // features [B or 2B, L, D], masks [B or 2B, L]
  torch::Tensor guidance;                       // [1, 1, X] per channel (guidance_weights); undefined: none
  int64_t batch = 0;                            // B
};
GuidedConditions prepare_guided(Think2SingNet& net, const Conditions& cond, const std::array<double, 4>& region_guidance);

// The x0 prediction of the B windows at diffusion step t, guided per channel:
// x0 = x0_uncond + w (x0_cond - x0_uncond). x_t: [B, L, X] -> [B, L, X]
torch::Tensor guided_x0(Think2SingNet& net, const GuidedConditions& cond, const torch::Tensor& x_t, int64_t t);

// Deterministic DDIM (eta = 0) of B windows from x_T = noise [B, L, X] with guided_x0; the
// regression baseline is one pass from a zero input at t = 0. Returns the last x0 prediction
// [B, L, X]. Inpainting (the windows of a long song): where hold [B, L, 1] > 0 the frames are held to
// `known` [B, L, X] — before every denoising step x_t becomes hold q(x_t | known) + (1 - hold) x_t with
// the same noise (the replacement method of MDM's in-betweening), softly, so that the window
// continues what is known without a kink where the constraint ends. Undefined hold: none.
torch::Tensor ddim_sample(Think2SingNet& net, const DiffusionSchedule& schedule, const Conditions& cond,
                          const torch::Tensor& noise, int steps, const std::array<double, 4>& region_guidance,
                          const torch::Tensor& known = {}, const torch::Tensor& hold = {});
torch::Tensor ddim_sample(Think2SingNet& net, const DiffusionSchedule& schedule, const GuidedConditions& cond,
                          const torch::Tensor& noise, int steps, const torch::Tensor& known = {},
                          const torch::Tensor& hold = {});

// Total number of parameters.
int64_t count_parameters(const torch::nn::Module& m);

}  // namespace t2s::model
