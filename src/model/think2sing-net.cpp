#include "think2sing-net.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "think2sing/core/error.h"

namespace t2s::model {

namespace nn = torch::nn;

nn::TransformerEncoder make_encoder(int d_model, int heads, int ff_mult, int layers) {
  auto layer = nn::TransformerEncoderLayerOptions(d_model, heads)
                   .dim_feedforward(static_cast<int64_t>(d_model) * ff_mult)
                   .dropout(0.0)
                   .activation(torch::kGELU);
  return nn::TransformerEncoder(nn::TransformerEncoderOptions(layer, layers));
}

torch::Tensor sinusoidal_table(int64_t length, int64_t dim) {
  auto pos = torch::arange(length, torch::kFloat64).unsqueeze(1);                     // [N, 1]
  auto i = torch::arange(0, dim, 2, torch::kFloat64);                                  // [dim/2]
  auto freq = torch::exp(-std::log(10000.0) * i / static_cast<double>(dim));           // [dim/2]
  auto arg = pos * freq.unsqueeze(0);                                                  // [N, dim/2]
  auto table = torch::zeros({length, dim}, torch::kFloat64);
  table.index_put_({torch::indexing::Slice(), torch::indexing::Slice(0, torch::indexing::None, 2)}, torch::sin(arg));
  table.index_put_({torch::indexing::Slice(), torch::indexing::Slice(1, torch::indexing::None, 2)},
                   torch::cos(arg).narrow(1, 0, dim / 2));
  return table.to(torch::kFloat32);
}

namespace {
// Seq-first transformer on batch-first input. x: [B, L, D] -> [B, L, D]
torch::Tensor run_encoder(nn::TransformerEncoder& enc, const torch::Tensor& x, const torch::Tensor& pad = {}) {
  return enc->forward(x.transpose(0, 1), {}, pad).transpose(0, 1);
}
torch::Tensor frames_pe(const torch::Tensor& table, int64_t length) {
  // beyond the table the encoding repeats (windows longer than 4096 frames are split by the caller)
  if (length <= table.size(0)) return table.narrow(0, 0, length);
  auto idx = torch::arange(length, torch::TensorOptions().dtype(torch::kLong).device(table.device())).remainder(table.size(0));
  return table.index_select(0, idx);
}
}  // namespace

// ---- audio encoder ----
AudioEncoderImpl::AudioEncoderImpl(const ModelConfig& c, ScriptEncoder plugged) : script_(std::move(plugged)) {
  if (c.audio_encoder_dim > 0) {  // pretrained TorchScript encoder (frozen) + trainable adapter
    if (!script_ || script_.out_dim != c.audio_encoder_dim)
      throw UserError("the model config needs a TorchScript audio encoder of width " + std::to_string(c.audio_encoder_dim));
    adapter_ = register_module("adapter", nn::Linear(c.audio_encoder_dim, c.d_model));
    return;
  }
  // temporal convolutions (kernel 5, same padding) written as unfold + Linear (equivalent to Conv1d).
  // With GELU after these layers, Debian's libtorch 1.13 CPU build gave nondeterministic garbage
  // gradients (norms 1e12..inf) on their weights in our runs; SiLU does not (root cause not isolated).
  conv1_ = register_module("conv1", nn::Linear(static_cast<int64_t>(c.audio_channels()) * kKernel, c.d_model));
  conv2_ = register_module("conv2", nn::Linear(static_cast<int64_t>(c.d_model) * kKernel, c.d_model));
  encoder_ = register_module("encoder", make_encoder(c.d_model, c.heads, c.ff_mult, c.audio_layers));
}

namespace {
// x: [B, L, C] -> windows of k frames around each frame (zero padded): [B, L, C * k]
torch::Tensor frame_windows(const torch::Tensor& x, int64_t k) {
  const int64_t B = x.size(0), L = x.size(1), C = x.size(2);
  auto padded = torch::constant_pad_nd(x, {0, 0, k / 2, k / 2});  // pad time on both sides
  return padded.unfold(1, k, 1).reshape({B, L, C * k});
}
}  // namespace

torch::Tensor AudioEncoderImpl::forward(const torch::Tensor& audio) {
  // a plugged encoder hears the 84 acoustic channels (not an arch-3 model's beat phase):
  // [B, L, 84] -> [B, L, C] -> [B, L, D]
  if (script_) return adapter_->forward(script_.forward(audio.narrow(2, 0, kAudioChannels)));
  // audio: [B, L, 84 or 90 (arch 3)] -> conv(k=5) [B, L, D] -> conv(k=5) [B, L, D] -> transformer [B, L, D]
  auto h = torch::silu(conv1_->forward(frame_windows(audio, kKernel)));
  h = torch::silu(conv2_->forward(frame_windows(h, kKernel)));
  return run_encoder(encoder_, h);
}

// ---- Audio-driven Motion Initializer ----
MotionInitializerImpl::MotionInitializerImpl(const ModelConfig& c) : steps_(c.diffusion_steps) {
  x_in_ = register_module("x_in", nn::Linear(c.x_dim(), c.d_model));
  t_mlp1_ = register_module("t_mlp1", nn::Linear(c.d_model, c.d_model));
  t_mlp2_ = register_module("t_mlp2", nn::Linear(c.d_model, c.d_model));
  encoder_ = register_module("encoder", make_encoder(c.d_model, c.heads, c.ff_mult, c.init_layers));
  out_ = register_module("out", nn::Linear(c.d_model, c.d_model));
  step_table_ = register_buffer("step_table", sinusoidal_table(c.diffusion_steps, c.d_model));
  frame_table_ = register_buffer("frame_table", sinusoidal_table(4096, c.d_model));
}

torch::Tensor MotionInitializerImpl::forward(const torch::Tensor& audio_feat, const torch::Tensor& x_t,
                                             const torch::Tensor& t) {
  // audio_feat: [B, L, D], x_t: [B, L, X], t: [B] -> z: [B, L, D]
  const int64_t L = audio_feat.size(1);
  auto temb = t_mlp2_->forward(torch::silu(t_mlp1_->forward(step_table_.index_select(0, t))));  // [B, D]
  auto h = audio_feat + x_in_->forward(x_t) + temb.unsqueeze(1) + frames_pe(frame_table_, L).unsqueeze(0);
  return out_->forward(run_encoder(encoder_, h));
}

// ---- subtitle text encoder ----
TextEncoderImpl::TextEncoderImpl(const ModelConfig& c, int num_ids, ScriptEncoder plugged)
    : max_pool_(c.arch >= 2), script_(std::move(plugged)) {
  if (c.text_encoder_dim > 0) {  // pretrained TorchScript encoder (frozen) + trainable adapter
    if (!script_ || script_.out_dim != c.text_encoder_dim)
      throw UserError("the model config needs a TorchScript text encoder of width " + std::to_string(c.text_encoder_dim));
    adapter_ = register_module("adapter", nn::Linear(c.text_encoder_dim, c.d_model));
    return;
  }
  embed_ = register_module("embed", nn::Embedding(nn::EmbeddingOptions(num_ids, c.text_dim).padding_idx(0)));
  pos_ = register_module("pos", nn::Embedding(c.text_max_tokens, c.text_dim));
  encoder_ = register_module("encoder", make_encoder(c.text_dim, std::max(1, c.text_dim / 32), 2, c.text_layers));
  project_ = register_module("project", nn::Linear(c.text_dim * (max_pool_ ? 2 : 1), c.d_model));
}

torch::Tensor TextEncoderImpl::forward(const torch::Tensor& tokens) {
  // tokens: [N, K] -> token features [N, K, Dt] -> masked mean over tokens [N, Dt] (arch 2: with the
  // masked max, [N, 2 Dt]) -> Linear -> [N, D]
  if (script_) return adapter_->forward(script_.forward(tokens));  // [N, K] -> [N, C] -> [N, D]
  const int64_t K = tokens.size(1);
  auto pad = tokens.eq(0);
  // a description without any word keeps its first (padding) token so that attention has a key
  pad.select(1, 0).fill_(false);
  auto h = embed_->forward(tokens) + pos_->forward(torch::arange(K, tokens.options().dtype(torch::kLong))).unsqueeze(0);
  h = run_encoder(encoder_, h, pad);
  auto keep = (~pad).to(torch::kFloat32).unsqueeze(2);  // [N, K, 1]
  auto pooled = (h * keep).sum(1) / keep.sum(1).clamp_min(1.0);
  if (max_pool_) pooled = torch::cat({pooled, std::get<0>(h.masked_fill(pad.unsqueeze(2), -1e4).max(1))}, -1);
  return project_->forward(pooled);
}

// ---- time-aligned subtitle features ----
SubtitleFeaturesImpl::SubtitleFeaturesImpl(const ModelConfig& c) : max_relative_(c.max_relative) {
  pe_ = register_module("relative_pe", nn::Embedding(c.max_relative, c.d_model));
  if (c.arch >= 2) {
    end_pe_ = register_module("end_relative_pe", nn::Embedding(c.max_relative, c.d_model));
    null_ = register_parameter("null_embedding", torch::randn({4, c.d_model}) * 0.02);
  }
  torch::NoGradGuard g;
  pe_->weight.normal_(0.0, 0.02);
  if (end_pe_) end_pe_->weight.normal_(0.0, 0.02);
}

std::pair<torch::Tensor, torch::Tensor> SubtitleFeaturesImpl::forward(const torch::Tensor& emb,
                                                                      const RegionLayout& layout) {
  // emb: [N, D], layout.index/offset: [B, L] -> f_r: [B, L, D], mask: [B, L]
  auto mask = layout.index.ge(0);
  const int64_t B = layout.index.size(0), L = layout.index.size(1), D = pe_->weight.size(1);
  if (emb.size(0) == 0 || !mask.any().item<bool>()) return {torch::zeros({B, L, D}, pe_->weight.options()), mask};
  auto idx = layout.index.clamp_min(0).reshape({-1});
  auto rep = emb.index_select(0, idx).reshape({B, L, D});                          // emb_{r,s} over its interval
  auto pe = pe_->forward(layout.offset.clamp(0, max_relative_ - 1));                // PE(i - tau_start): [B, L, D]
  if (end_pe_) pe = pe + end_pe_->forward(layout.remaining.clamp(0, max_relative_ - 1));  // + PE(tau_end - 1 - i)
  auto f = (rep + pe) * mask.unsqueeze(2).to(torch::kFloat32);                      // 0 outside any subtitle
  return {f, mask};
}

// ---- Semantic Modulation ----
SemanticModulationImpl::SemanticModulationImpl(int d) : d_(d) {
  tq_ = register_module("tq", nn::Linear(d, d));
  tk_ = register_module("tk", nn::Linear(d, d));
  tv_ = register_module("tv", nn::Linear(d, d));
  cq_ = register_module("cq", nn::Linear(d, d));
  ck_ = register_module("ck", nn::Linear(d, d));
  cv_ = register_module("cv", nn::Linear(d, d));
  norm_ = register_module("norm", nn::LayerNorm(nn::LayerNormOptions({d})));
  ada_ = register_module("ada", nn::Linear(d, 2 * d));
  torch::NoGradGuard g;
  ada_->weight.zero_();  // Delta z = 0 at init: the mapper starts as the identity on z
  ada_->bias.zero_();
}

torch::Tensor SemanticModulationImpl::align(const torch::Tensor& z, const torch::Tensor& f, const torch::Tensor& mask) {
  // Temporal attention: Q_T = f W, K_T = z W, A_T = softmax((Q K^T + M_r) / sqrt(D)): [B, L, L].
  // M_r is a large finite negative (not -inf) and the attention is multiplied by the pair mask, so
  // a row with no subtitle frame gives exactly zero and gradients stay finite.
  const int64_t L = z.size(1);
  auto pair = mask.unsqueeze(2).logical_and(mask.unsqueeze(1));                     // [B, L, L]
  auto scores = torch::matmul(tq_->forward(f), tk_->forward(z).transpose(1, 2)) / std::sqrt(static_cast<double>(d_));
  scores = scores.masked_fill(pair.logical_not(), -1e4);
  auto a_t = torch::softmax(scores, -1) * pair.to(torch::kFloat32);
  auto temporal = torch::matmul(a_t, tv_->forward(z));                              // [B, L, D]
  // Channel attention: A_C = softmax(Q_C^T K_C / sqrt(L)): [B, D, D]; applied to V_C = z W: [B, L, D].
  auto a_c = torch::softmax(torch::matmul(cq_->forward(f).transpose(1, 2), ck_->forward(z)) /
                                std::sqrt(static_cast<double>(L)), -1);
  auto channel = torch::matmul(cv_->forward(z), a_c.transpose(1, 2));               // [B, L, D]
  return temporal + channel;
}

torch::Tensor SemanticModulationImpl::forward(const torch::Tensor& z, const torch::Tensor& f, const torch::Tensor& mask) {
  // z, f: [B, L, D] -> z + gamma(f) * LN(f~) + beta(f): [B, L, D]
  auto gb = ada_->forward(f).chunk(2, -1);
  return z + gb[0] * norm_->forward(align(z, f, mask)) + gb[1];
}

// ---- Component Mapper ----
ComponentMapperImpl::ComponentMapperImpl(int d, int layers, int out_dim) {
  layers_ = register_module("layers", nn::ModuleList());
  for (int i = 0; i < layers; ++i) layers_->push_back(SemanticModulation(d));
  norm_ = register_module("norm", nn::LayerNorm(nn::LayerNormOptions({d})));
  head_ = register_module("head", nn::Linear(d, out_dim));
}

torch::Tensor ComponentMapperImpl::forward(torch::Tensor z, const torch::Tensor& f, const torch::Tensor& mask) {
  // z: [B, L, D] -> modulated [B, L, D] -> [B, L, out]
  for (const auto& layer : *layers_) z = layer->as<SemanticModulation>()->forward(z, f, mask);
  return head_->forward(norm_->forward(z));
}

// ---- Intensity2Motion ----
Intensity2MotionImpl::Intensity2MotionImpl(const ModelConfig& c) {
  with_range_ = c.arch < 2;
  in_ = register_module("input", nn::Linear(with_range_ ? kIntensityDims + 2 * kIntensityDims : c.intensity_dims(), c.i2m_dim));
  encoder_ = register_module("encoder", make_encoder(c.i2m_dim, std::max(1, c.i2m_dim / 32), c.ff_mult, c.i2m_layers));
  out_ = register_module("out", nn::Linear(c.i2m_dim, c.num_expressions + 3));
  frame_table_ = register_buffer("frame_table", sinusoidal_table(4096, c.i2m_dim));
}

torch::Tensor Intensity2MotionImpl::forward(const torch::Tensor& intensity, const torch::Tensor& range) {
  // arch 1: intensity [B, L, 42], range [B, 84] broadcast over L -> [B, L, 126]; arch 2: [B, L, 84]
  // -> [B, L, i2m] -> [B, L, E + 3]
  const int64_t L = intensity.size(1);
  if (with_range_ && !range.defined()) throw InternalError("Intensity2Motion (arch 1) needs the window range");
  auto h = with_range_ ? torch::cat({intensity, range.unsqueeze(1).expand({-1, L, -1})}, -1) : intensity;
  h = in_->forward(h) + frames_pe(frame_table_, L).unsqueeze(0);
  return out_->forward(run_encoder(encoder_, h));
}

// ---- the denoiser ----
Think2SingNetImpl::Think2SingNetImpl(const ModelConfig& c, int num_ids, const PluggedEncoders& plugged) : config_(c) {
  audio_encoder = register_module("audio_encoder", AudioEncoder(c, plugged.audio));
  initializer = register_module("initializer", MotionInitializer(c));
  text_encoder = register_module("text_encoder", TextEncoder(c, num_ids, plugged.text));
  subtitle_features = register_module("subtitle_features", SubtitleFeatures(c));
  static constexpr const char* kNames[4] = {"mapper_eyebrows", "mapper_eyes", "mapper_mouth", "mapper_neck"};
  for (int r = 0; r < 4; ++r)
    mappers[r] = register_module(kNames[r], ComponentMapper(c.d_model, c.mapper_layers, c.mapper_out(r)));
}

torch::Tensor Think2SingNetImpl::forward(const torch::Tensor& x_t, const torch::Tensor& t, const Conditions& cond) {
  // x_t: [B, L, X] -> x0_hat: [B, L, X]
  return denoise(audio_encoder->forward(cond.audio), x_t, t, subtitle_context(cond));
}

Think2SingNetImpl::SubtitleContext Think2SingNetImpl::subtitle_context(const Conditions& cond, bool one_by_one) {
  // cond.audio: [B, L, 84] -> features [B, L, D], masks [B, L] per region
  const int64_t B = cond.audio.size(0), L = cond.audio.size(1), D = config_.d_model;
  const auto options = cond.audio.options();
  torch::Tensor emb = torch::zeros({0, D}, options);  // [N, D]
  if (cond.tokens.defined() && cond.tokens.size(0) > 0) {
    if (!one_by_one) {
      emb = text_encoder->forward(cond.tokens);
    } else {
      std::vector<torch::Tensor> rows;
      for (int64_t n = 0; n < cond.tokens.size(0); ++n) rows.push_back(text_encoder->forward(cond.tokens.narrow(0, n, 1)));
      emb = torch::cat(rows, 0);
    }
  }
  SubtitleContext ctx;
  for (int r = 0; r < 4; ++r) {
    if (config_.uses_subtitles() && cond.layout[r].index.defined()) {
      RegionLayout layout = cond.layout[r];
      torch::Tensor dropped;  // [B] bool: this region's subtitles dropped in these rows
      if (cond.keep.defined()) {
        dropped = (cond.keep.dim() == 2 ? cond.keep.select(1, r) : cond.keep).logical_not();
        layout.index = layout.index.masked_fill(dropped.unsqueeze(1), -1);
      }
      std::tie(ctx.features[r], ctx.masks[r]) = subtitle_features->forward(emb, layout);
      const torch::Tensor null = subtitle_features->null_embedding(r);
      if (null.defined() && dropped.defined())  // dropped rows: the null embedding on every frame (arch 2)
        ctx.features[r] = torch::where(dropped.view({B, 1, 1}), null.view({1, 1, D}).expand({B, L, D}), ctx.features[r]);
    } else {
      ctx.features[r] = torch::zeros({B, L, D}, options);
      ctx.masks[r] = torch::zeros({B, L}, options.dtype(torch::kBool));
    }
  }
  return ctx;
}

torch::Tensor Think2SingNetImpl::denoise(const torch::Tensor& audio_feat, const torch::Tensor& x_t,
                                         const torch::Tensor& t, const SubtitleContext& subtitles) {
  // audio_feat: [B, L, D], x_t: [B, L, X], t: [B] -> [B, L, X]
  auto z = initializer->forward(audio_feat, x_t, t);  // shared latent [B, L, D]
  std::array<torch::Tensor, 4> out;
  for (int r = 0; r < 4; ++r) out[r] = mappers[r]->forward(z, subtitles.features[r], subtitles.masks[r]);
  if (config_.uses_intensity())  // [neck 3, brows 10, eyes 12, mouth 20]
    return torch::cat({out[3], out[0], out[1], out[2]}, -1);
  return torch::cat({out[3], out[0] + out[1] + out[2]}, -1);  // [neck 3, expression E + jaw 3]
}

torch::Tensor guidance_weights(const ModelConfig& c, const std::array<double, 4>& g) {
  std::vector<float> w(static_cast<std::size_t>(c.x_dim()));
  std::fill_n(w.begin(), kNeckDims, static_cast<float>(g[3]));
  if (c.uses_intensity()) {
    std::size_t k = kNeckDims;
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < c.region_intensity_dims(r); ++j) w[k++] = static_cast<float>(g[r]);
  } else {
    std::fill(w.begin() + kNeckDims, w.end(), static_cast<float>(std::max({g[0], g[1], g[2]})));
  }
  return torch::tensor(w).view({1, 1, -1});
}

GeneratorNetImpl::GeneratorNetImpl(const ModelConfig& c, int num_ids, const PluggedEncoders& plugged) {
  denoiser = register_module("denoiser", Think2SingNet(c, num_ids, plugged));
  if (c.uses_intensity()) i2m = register_module("intensity2motion", Intensity2Motion(c));
}

PluggedEncoders GeneratorNetImpl::plugged() const {
  return {denoiser->audio_encoder->plugged(), denoiser->text_encoder->plugged()};
}

void move_to(GeneratorNet& net, const torch::Device& device) {
  if (device.is_cpu() && net->parameters().front().device().is_cpu()) return;
  net->to(device);
  net->denoiser->audio_encoder->plugged().to(device);
  net->denoiser->text_encoder->plugged().to(device);
}

// ---- diffusion ----
DiffusionSchedule::DiffusionSchedule(const ModelConfig& c) {
  const int T = c.diffusion_steps;
  betas = T == 1 ? torch::full({1}, c.beta_end, torch::kFloat64)
                 : torch::linspace(c.beta_start, c.beta_end, T, torch::TensorOptions().dtype(torch::kFloat64));
  alphas_cumprod = torch::cumprod(1.0 - betas, 0);
}

torch::Tensor DiffusionSchedule::q_sample(const torch::Tensor& x0, const torch::Tensor& t, const torch::Tensor& noise) const {
  // x0, noise: [B, L, X], t: [B] -> x_t: [B, L, X]
  auto abar = alphas_cumprod.index_select(0, t.cpu()).to(x0.device(), torch::kFloat32).view({-1, 1, 1});
  return abar.sqrt() * x0 + (1.0 - abar).sqrt() * noise;
}

std::vector<int64_t> ddim_timesteps(int diffusion_steps, int steps) {
  steps = std::clamp(steps, 1, diffusion_steps);
  std::vector<int64_t> ts;
  for (int i = 0; i < steps; ++i)
    ts.push_back(static_cast<int64_t>(std::llround((diffusion_steps - 1) * (1.0 - static_cast<double>(i) / steps))));
  return ts;
}

GuidedConditions prepare_guided(Think2SingNet& net, const Conditions& cond, const std::array<double, 4>& region_guidance) {
  // cond.audio: [B, L, 84] -> audio_feat [B or 2B, L, D] + subtitle context
  torch::NoGradGuard no_grad;
  GuidedConditions g;
  g.batch = cond.audio.size(0);
  const bool cfg = net->config().uses_subtitles() &&
                   std::any_of(region_guidance.begin(), region_guidance.end(), [](double w) { return w != 1.0; });
  g.audio_feat = net->audio_encoder->forward(cond.audio);
  if (!cfg) {
    g.subtitles = net->subtitle_context(cond, /*one_by_one=*/true);
    return g;
  }
  g.guidance = guidance_weights(net->config(), region_guidance).to(cond.audio.device());
  Conditions both = cond;
  g.audio_feat = torch::cat({g.audio_feat, g.audio_feat}, 0);
  both.audio = torch::cat({cond.audio, cond.audio}, 0);
  for (auto& l : both.layout)
    l = {torch::cat({l.index, l.index}, 0), torch::cat({l.offset, l.offset}, 0), torch::cat({l.remaining, l.remaining}, 0)};
  auto keep = cond.keep.defined() ? cond.keep : torch::ones({g.batch, 4}, cond.audio.options().dtype(torch::kBool));
  both.keep = torch::cat({keep, torch::zeros_like(keep)}, 0);
  g.subtitles = net->subtitle_context(both, /*one_by_one=*/true);
  return g;
}

torch::Tensor guided_x0(Think2SingNet& net, const GuidedConditions& cond, const torch::Tensor& x_t, int64_t t) {
  // x_t: [B, L, X] -> x0: [B, L, X]
  const auto long_options = x_t.options().dtype(torch::kLong);
  if (!cond.guidance.defined()) return net->denoise(cond.audio_feat, x_t, torch::full({cond.batch}, t, long_options), cond.subtitles);
  auto out = net->denoise(cond.audio_feat, torch::cat({x_t, x_t}, 0), torch::full({2 * cond.batch}, t, long_options),
                          cond.subtitles);  // [2B, L, X]
  auto x0_c = out.narrow(0, 0, cond.batch), x0_u = out.narrow(0, cond.batch, cond.batch);
  return x0_u + cond.guidance * (x0_c - x0_u);
}

torch::Tensor ddim_sample(Think2SingNet& net, const DiffusionSchedule& schedule, const Conditions& cond,
                          const torch::Tensor& noise, int steps, const std::array<double, 4>& region_guidance,
                          const torch::Tensor& known, const torch::Tensor& hold) {
  // noise: [B, L, X] -> x0: [B, L, X]
  torch::NoGradGuard no_grad;
  return ddim_sample(net, schedule, prepare_guided(net, cond, region_guidance), noise, steps, known, hold);
}

torch::Tensor ddim_sample(Think2SingNet& net, const DiffusionSchedule& schedule, const GuidedConditions& g,
                          const torch::Tensor& noise, int steps, const torch::Tensor& known, const torch::Tensor& hold) {
  // noise, known: [B, L, X], hold: [B, L, 1] -> x0: [B, L, X]
  torch::NoGradGuard no_grad;
  if (!net->config().uses_diffusion()) return guided_x0(net, g, torch::zeros_like(noise), 0);
  auto inpaint = [&](const torch::Tensor& x, int64_t t) {
    if (!hold.defined()) return x;
    const double abar = schedule.alphas_cumprod[t].item<double>();
    return hold * (std::sqrt(abar) * known + std::sqrt(1.0 - abar) * noise) + (1 - hold) * x;
  };
  const auto ts = ddim_timesteps(schedule.steps(), steps);
  auto x = inpaint(noise, ts.front());
  torch::Tensor x0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    x0 = guided_x0(net, g, x, ts[i]);
    if (i + 1 == ts.size()) break;
    x = inpaint(ddim_step(schedule, x, x0, ts[i], ts[i + 1]), ts[i + 1]);
  }
  return x0;
}

torch::Tensor ddim_step(const DiffusionSchedule& schedule, const torch::Tensor& x_t, const torch::Tensor& x0, int64_t t,
                        int64_t t_prev) {
  // x_t, x0: [..., X] -> x_{t_prev}: [..., X]
  const double abar = schedule.alphas_cumprod[t].item<double>();
  const double abar_prev = schedule.alphas_cumprod[t_prev].item<double>();
  auto eps = (x_t - std::sqrt(abar) * x0) / std::sqrt(1.0 - abar);
  return std::sqrt(abar_prev) * x0 + std::sqrt(1.0 - abar_prev) * eps;
}

Conditions to_device(const Conditions& cond, const torch::Device& device) {
  if (device.is_cpu()) return cond;
  auto move = [&](const torch::Tensor& t) { return t.defined() ? t.to(device) : t; };
  Conditions out;
  out.audio = move(cond.audio);
  out.tokens = move(cond.tokens);
  out.keep = move(cond.keep);
  for (int r = 0; r < 4; ++r)
    out.layout[r] = {move(cond.layout[r].index), move(cond.layout[r].offset), move(cond.layout[r].remaining)};
  return out;
}

Conditions make_conditions(torch::Tensor audio, const std::vector<std::vector<WindowSubtitle>>& windows,
                           const SubtitleTokenizer& tokenizer, const ModelConfig& c) {
  Conditions cond;
  const int64_t B = audio.size(0), L = audio.size(1);
  cond.audio = std::move(audio);
  std::map<std::string, int64_t> unique;
  std::vector<int64_t> tokens;
  for (int r = 0; r < 4; ++r)
    cond.layout[r] = {torch::full({B, L}, -1, torch::kLong), torch::zeros({B, L}, torch::kLong), torch::zeros({B, L}, torch::kLong)};
  for (int64_t b = 0; b < B && b < static_cast<int64_t>(windows.size()); ++b) {
    for (const WindowSubtitle& w : windows[b]) {
      auto [it, fresh] = unique.emplace(w.text, static_cast<int64_t>(unique.size()));
      if (fresh) {
        auto ids = tokenizer.encode(w.text, c.text_max_tokens);
        tokens.insert(tokens.end(), ids.begin(), ids.end());
      }
      const int r = static_cast<int>(w.region);
      auto idx = cond.layout[r].index.accessor<int64_t, 2>();
      auto off = cond.layout[r].offset.accessor<int64_t, 2>();
      auto rem = cond.layout[r].remaining.accessor<int64_t, 2>();
      for (int i = std::max(0, w.begin); i < std::min<int64_t>(w.end, L); ++i) {
        idx[b][i] = it->second;
        off[b][i] = i - w.start_offset;
        rem[b][i] = std::max(0, w.end_offset - 1 - i);
      }
    }
  }
  cond.tokens = torch::tensor(tokens, torch::kLong).view({static_cast<int64_t>(unique.size()), c.text_max_tokens});
  cond.keep = torch::ones({B, 4}, torch::kBool);
  return cond;
}

int64_t count_parameters(const torch::nn::Module& m) {
  int64_t n = 0;
  for (const auto& p : m.parameters()) n += p.numel();
  return n;
}

}  // namespace t2s::model
