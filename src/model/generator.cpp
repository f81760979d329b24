#include "think2sing/model/generator.h"

#include <torch/torch.h>

#include <numeric>
#include <sstream>

#include "compute-device.h"
#include "think2sing-net.h"
#include "window-sampler.h"
#include "think2sing/core/error.h"
#include "think2sing/intensity/motion-intensity.h"
#include "think2sing/model/checkpoint-file.h"
#include "think2sing/model/model-inputs.h"
#include "think2sing/motion/arkit-range.h"
#include "think2sing/motion/jaw-voicing.h"
#include "think2sing/runtime/build-info.h"

namespace t2s {

struct Generator::Impl {
  ModelConfig config;
  NormStats stats;
  SubtitleTokenizer tokenizer{std::vector<std::string>{}, 1};
  model::GeneratorNet net{nullptr};
  std::unique_ptr<model::DiffusionSchedule> schedule;
  std::vector<std::string> expression_names;
  int window = 120;
  int step = 0;
  std::int64_t parameters = 0;
  nlohmann::json header;  // the checkpoint's, for save_release
  torch::Device device{torch::kCPU};
};

Generator::Generator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Generator::~Generator() = default;
Generator::Generator(Generator&&) noexcept = default;
Generator& Generator::operator=(Generator&&) noexcept = default;

const ModelConfig& Generator::config() const { return impl_->config; }
const std::string& Generator::head_model() const { return impl_->config.head_model; }
int Generator::window() const { return impl_->window; }
int Generator::overlap(const GenerateOptions& options) const {
  return options.overlap < 0 ? impl_->window / 4 : options.overlap;
}
std::int64_t Generator::parameters() const { return impl_->parameters; }
int Generator::proxy_dims() const { return impl_->config.intensity_dims(); }

double limit_neck_angle(double radians, double knee, double limit) {
  const double span = limit - knee, a = std::abs(radians);
  if (a <= knee) return radians;
  return std::copysign(knee + span * std::tanh((a - knee) / span), radians);
}

std::array<NeckLimit, 3> neck_limits(const std::vector<float>& neck_p99) {
  const double deg = M_PI / 180.0, ceiling = kNeckLimitDeg * deg;
  std::array<NeckLimit, 3> out;
  for (std::size_t j = 0; j < 3; ++j) {
    const double knee = neck_p99.size() == 3 ? std::min<double>(neck_p99[j], ceiling / kNeckHeadroom) : kNeckKneeDeg * deg;
    out[j] = {knee, neck_p99.size() == 3 ? knee * kNeckHeadroom : ceiling};
  }
  return out;
}
int Generator::trained_steps() const { return impl_->step; }

Generator Generator::load(const std::filesystem::path& path, const std::string& device) {
  CheckpointFile f = read_checkpoint_file(path);
  auto impl = std::make_unique<Impl>();
  impl->device = model::resolve_device(device);
  try {
    const auto& h = f.header;
    if (h.value("kind", "") != "think2sing-generator") throw InputError(path.string(), "not a generator checkpoint");
    impl->config = model_config_from_json(h.at("config"));
    impl->stats = norm_stats_from_json(h.at("norm"));
    impl->tokenizer = SubtitleTokenizer(h.at("vocabulary").get<std::vector<std::string>>(), impl->config.hash_buckets);
    impl->expression_names = h.at("expression_names").get<std::vector<std::string>>();
    impl->window = checkpoint_header_int(f, "/train/window", path);
    impl->step = checkpoint_header_int(f, "/step", path);
    impl->header = h;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("checkpoint header: ") + e.what());
  } catch (const InputError&) {
    throw;
  } catch (const UserError& e) {
    throw InputError(path.string(), e.what());  // a bad config, named with its file
  }
  if (f.archive.empty()) throw InputError(path.string(), "checkpoint holds no weights (its archive is empty)");
  if (impl->window < 1 || impl->window > 65536)
    throw InputError(path.string(), "checkpoint header: window of " + std::to_string(impl->window) + " frames is not in [1, 65536]");
  if (static_cast<int>(impl->stats.motion_mean.size()) != impl->config.num_expressions + 3)
    throw InputError(path.string(), "checkpoint header: normalisation stats do not match the config");
  if (impl->stats.audio_mean.size() < static_cast<std::size_t>(impl->config.audio_channels()))
    throw InputError(path.string(), "checkpoint header: an arch-3 model needs 90 audio normalisation values");
  if (impl->config.arch >= 2 && impl->config.uses_intensity() && impl->stats.intensity_scale.size() != kSignedIntensityDims)
    throw InputError(path.string(), "checkpoint header: an arch-2 model needs the 84 intensity_scale values");
  try {
    torch::serialize::InputArchive root, m;
    std::istringstream in(f.archive);
    root.load_from(in, torch::Device(torch::kCPU));
    const ModelConfig& c = impl->config;
    auto plugged = model::read_plugged_encoders(root, c.audio_encoder_dim, c.text_encoder_dim, c.text_max_tokens, path.string());
    impl->net = model::GeneratorNet(c, impl->tokenizer.num_ids(), plugged);
    root.read("model", m);
    impl->net->load(m);
  } catch (const c10::Error& e) {
    throw InputError(path.string(), std::string("checkpoint weights do not match the model: ") + e.what_without_backtrace());
  }
  model::move_to(impl->net, impl->device);
  impl->net->eval();
  impl->schedule = std::make_unique<model::DiffusionSchedule>(impl->config);
  impl->parameters = model::count_parameters(*impl->net);
  return Generator(std::move(impl));
}

void Generator::save_release(const std::filesystem::path& path) const {
  CheckpointFile f;
  f.header = impl_->header;
  f.header.erase("adaptive_weights");
  f.header["released"] = true;
  torch::serialize::OutputArchive root, m;
  impl_->net->save(m);
  root.write("model", m);
  model::write_plugged_encoders(root, impl_->net->plugged());
  std::ostringstream out;
  root.save_to(out);
  f.archive = out.str();
  write_checkpoint_file(path, f);
}

namespace {

// Normalised motion [T, E + 3] (expression then jaw) -> out's expression and jaw pose.
void denormalise_motion(const torch::Tensor& motion, const NormStats& stats, int E, MotionSequence& out) {
  auto ma = motion.accessor<float, 2>();
  for (std::int64_t f = 0; f < motion.size(0); ++f) {
    const std::size_t u = static_cast<std::size_t>(f);
    for (int j = 0; j < E; ++j) out.expression[u * E + j] = ma[f][j] * stats.motion_std[j] + stats.motion_mean[j];
    for (int j = 0; j < 3; ++j)
      out.jaw_pose[u * 3 + j] = ma[f][E + j] * stats.motion_std[E + j] + stats.motion_mean[E + j];
  }
}

// The largest |intensity| handed to an arch-2 Intensity2Motion: the fixed scale is the training
// split's 99th percentile, so 2 is twice a strong motion of the corpus; beyond it is extrapolation.
constexpr double kMaxSignedIntensity = 2.0;

// The intensity part of x0 [B, L, X] -> motion [B, L, M] (normalised) through Intensity2Motion.
torch::Tensor intensities_to_motion(model::GeneratorNet& net, const ModelConfig& c, const NormStats& stats,
                                    const torch::Tensor& x0, const torch::Device& device) {
  const auto intensity = x0.narrow(2, kNeckDims, c.intensity_dims());
  if (c.arch >= 2) return net->i2m->forward(intensity.clamp(-kMaxSignedIntensity, kMaxSignedIntensity));
  auto range = torch::tensor(stats.range_mean).view({1, 84}).to(device) * 100.0;  // centimetres
  return net->i2m->forward(intensity.clamp(-1.0, 1.0), range.expand({x0.size(0), 84}));
}

}  // namespace

std::vector<int> window_starts(int frames, int window, int overlap) {
  std::vector<int> starts;
  if (frames <= 0) return starts;
  const int L = std::min(window, frames);
  const int hop = std::max(1, L - std::clamp(overlap, 0, L / 2));
  for (int s = 0;; s = std::min(s + hop, frames - L)) {
    starts.push_back(s);
    if (s + L >= frames) break;
  }
  return starts;
}

namespace {

// The noise x_T of the whole song [T, X]: window w's frames that no earlier window covers take
// rows of randn({L, X}) seeded from (seed, w), drawn on the CPU (the same on every device), so a
// frame's noise does not depend on the song's length.
torch::Tensor song_noise(std::uint64_t seed, const model::WindowLayout& layout, int64_t X) {
  auto noise = torch::empty({layout.frames(), X});
  int covered = 0;
  for (int w = 0; w < layout.windows(); ++w) {
    const int s = layout.starts()[static_cast<std::size_t>(w)], L = layout.length();
    auto gen = torch::make_generator<at::CPUGeneratorImpl>(seed * 1000003ull + static_cast<std::uint64_t>(w));
    auto rows = torch::randn({L, X}, gen);
    if (s + L > covered) noise.narrow(0, covered, s + L - covered).copy_(rows.narrow(0, covered - s, s + L - covered));
    covered = std::max(covered, s + L);
  }
  return noise;
}

// fn(windows) -> [count, L, C] over every window of the layout, in batches of at most `max_batch` on
// `workers` threads, cross-faded -> [T, C] (on fn's device).
torch::Tensor fuse_windows(const model::WindowLayout& layout, int max_batch, int workers,
                           const std::function<torch::Tensor(const std::vector<int>&)>& fn) {
  std::vector<int> all(static_cast<std::size_t>(layout.windows()));
  std::iota(all.begin(), all.end(), 0);
  const auto batches = model::split_batches(all, max_batch);
  std::vector<torch::Tensor> parts(batches.size());
  model::parallel_batches(static_cast<int>(batches.size()), workers,
                          [&](int k) { parts[static_cast<std::size_t>(k)] = fn(batches[static_cast<std::size_t>(k)]); });
  return layout.cross_fade(torch::cat(parts, 0));
}

}  // namespace

MotionSequence Generator::generate(const FrameFeatures& features, const std::vector<MotionSubtitle>& subtitles,
                                   const GenerateOptions& options, const Progress& progress) const {
  torch::NoGradGuard no_grad;
  const Impl& g = *impl_;
  const ModelConfig& c = g.config;
  const int T = static_cast<int>(features.frames());
  const int E = c.num_expressions, M = E + 3, X = c.x_dim();
  MotionSequence out = MotionSequence::zeros(static_cast<std::size_t>(T), static_cast<std::size_t>(E),
                                             static_cast<float>(features.fps), c.head_model);
  out.expression_names = g.expression_names;
  if (T == 0) return out;
  if (options.window_batch < 1) throw UserError("generate: window_batch must be >= 1");
  const std::vector<float> audio = audio_channels(features, options.beats);  // [T * 90]
  const int C = c.audio_channels();
  const int L = std::min(g.window, T);
  const model::WindowLayout layout(T, L, window_starts(T, g.window, overlap(options)));
  const int workers = options.workers > 0 ? options.workers : parallel_workers();
  auto& net = const_cast<model::GeneratorNet&>(g.net);
  std::array<double, 4> guidance;
  for (std::size_t r = 0; r < 4; ++r) guidance[r] = options.region_weight(r);
  // the conditions of a batch of windows: normalised audio [B, L, C] and their subtitles
  auto prepare = [&](const std::vector<int>& windows) {
    const int count = static_cast<int>(windows.size());
    auto a = torch::empty({count, L, C});
    float* ap = a.data_ptr<float>();
    std::vector<std::vector<WindowSubtitle>> subs(windows.size());
    for (int w = 0; w < count; ++w) {
      const int s = layout.starts()[static_cast<std::size_t>(windows[static_cast<std::size_t>(w)])];
      for (int i = 0; i < L; ++i)
        for (int j = 0; j < C; ++j)
          ap[(w * L + i) * C + j] = (audio[(s + i) * kInputChannels + j] - g.stats.audio_mean[j]) / g.stats.audio_std[j];
      if (c.uses_subtitles()) subs[static_cast<std::size_t>(w)] = window_subtitles(subtitles, features.fps, s, L);
    }
    return model::prepare_guided(net->denoiser, model::to_device(model::make_conditions(a, subs, g.tokenizer, c), g.device),
                                 guidance);
  };
  const auto noise = song_noise(options.seed, layout, X).to(g.device);
  // x0 and motion of every frame, normalised: [T, X] and [T, M]
  const auto x_windows = model::sample_windows(net->denoiser, *g.schedule, layout, prepare, noise, options.steps,
                                               options.window_batch, workers, progress);  // [W, L, X]
  const auto x_all = layout.cross_fade(x_windows);
  // each window's motion from its own intensities (not the cross-faded ones: a window's motion then
  // does not depend on its neighbours'), cross-faded like them
  const auto m_all = c.uses_intensity() ? fuse_windows(layout, options.window_batch, workers, [&](const std::vector<int>& ws) {
    auto index = torch::tensor(std::vector<int64_t>(ws.begin(), ws.end()), torch::kLong).to(x_windows.device());
    return intensities_to_motion(net, c, g.stats, x_windows.index_select(0, index), g.device);
  }) : x_all.narrow(1, kNeckDims, M);
  const auto x_cpu = x_all.cpu().contiguous();
  auto xa = x_cpu.accessor<float, 2>();
  const auto limits = neck_limits(g.stats.neck_p99);
  for (int f = 0; f < T; ++f)
    for (int j = 0; j < 3; ++j)
      out.neck_pose[static_cast<std::size_t>(f) * 3 + j] = static_cast<float>(
          limit_neck_angle(xa[f][j] * g.stats.neck_std[j] + g.stats.neck_mean[j], limits[j].knee, limits[j].limit));
  denormalise_motion(m_all.cpu().contiguous(), g.stats, E, out);
  finish_motion(out, features, options);
  return out;
}

void Generator::finish_motion(MotionSequence& out, const FrameFeatures& features, const GenerateOptions& options) const {
  JawVoicing voicing;
  if (options.jaw_follows_voice) {
    voicing = jaw_voicing(features, options.voice, options.voice_spans);
    apply_jaw_voicing(out, voicing, impl_->stats.motion_mean[static_cast<std::size_t>(impl_->config.num_expressions)]);
  }
  if (options.articulation)  // gated by the jaw stage's voice envelope (none with --free-jaw)
    apply_articulation(out, articulation_track(*options.articulation, options.voice ? *options.voice : features,
                                               out.frames(), out.fps, {}, voicing.loud));
  fold_to_arkit_range(out);  // what glb and livelink.csv will carry (motion/arkit-range.h)
  if (options.report)
    *options.report = {options.jaw_follows_voice, options.jaw_follows_voice && options.voice != nullptr, voicing.liveliness,
                       voicing.live, options.articulation ? options.articulation->phones.size() : 0};
}

MotionSequence Generator::map_intensities(const std::vector<float>& proxy, double fps, IntensityRange range) const {
  torch::NoGradGuard no_grad;
  const Impl& g = *impl_;
  const ModelConfig& c = g.config;
  if (!c.uses_intensity())
    throw UserError("the model '" + variant_name(c.variant) + "' predicts motion directly: it has no Intensity2Motion");
  const int P = c.intensity_dims();
  if (proxy.size() % static_cast<std::size_t>(P))
    throw InternalError("map_intensities: the proxy is not [T, " + std::to_string(P) + "]");
  const int T = static_cast<int>(proxy.size() / static_cast<std::size_t>(P));
  const int E = c.num_expressions;
  MotionSequence out = MotionSequence::zeros(static_cast<std::size_t>(T), static_cast<std::size_t>(E),
                                             static_cast<float>(fps), c.head_model);
  out.expression_names = g.expression_names;
  if (T == 0) return out;
  const int L = std::min(g.window, T);
  const model::WindowLayout layout(T, L, window_starts(T, g.window, g.window / 4));
  auto& net = const_cast<model::GeneratorNet&>(g.net);
  const auto m_all = fuse_windows(layout, 1, 1, [&](const std::vector<int>& ws) {
    const int s = layout.starts()[static_cast<std::size_t>(ws.front())];
    if (c.arch >= 2) {  // fixed scale: no window range
      std::vector<float> v(proxy.begin() + static_cast<std::ptrdiff_t>(s) * P, proxy.begin() + static_cast<std::ptrdiff_t>(s + L) * P);
      normalise_signed(v, g.stats.intensity_scale);
      auto x = torch::zeros({1, L, c.x_dim()});
      x.narrow(2, kNeckDims, P).copy_(torch::from_blob(v.data(), {1, L, P}));
      return intensities_to_motion(net, c, g.stats, x.to(g.device), g.device);
    }
    MotionIntensitySequence win =
        normalise_intensity(proxy.data() + static_cast<std::size_t>(s) * kIntensityDims, static_cast<std::size_t>(L));
    auto intensity = torch::from_blob(win.values.data(), {1, L, kIntensityDims}).clone().to(g.device);
    std::vector<float> r = g.stats.range_mean;
    if (range == IntensityRange::kWindow) {
      std::copy(win.min.begin(), win.min.end(), r.begin());
      std::copy(win.max.begin(), win.max.end(), r.begin() + kIntensityDims);
    }
    auto range_cm = torch::tensor(r).view({1, 2 * kIntensityDims}).to(g.device) * 100.0;
    return net->i2m->forward(intensity, range_cm);  // [1, L, M] normalised
  }).cpu().contiguous();
  denormalise_motion(m_all, g.stats, E, out);
  return out;
}

}  // namespace t2s
