#include "think2sing/model/generator.h"

#include <torch/torch.h>

#include <sstream>

#include "think2sing-net.h"
#include "think2sing/core/error.h"
#include "think2sing/model/checkpoint-file.h"
#include "think2sing/model/model-inputs.h"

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
};

Generator::Generator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Generator::~Generator() = default;
Generator::Generator(Generator&&) noexcept = default;
Generator& Generator::operator=(Generator&&) noexcept = default;

const ModelConfig& Generator::config() const { return impl_->config; }
const std::string& Generator::head_model() const { return impl_->config.head_model; }
int Generator::window() const { return impl_->window; }
std::int64_t Generator::parameters() const { return impl_->parameters; }
int Generator::trained_steps() const { return impl_->step; }

Generator Generator::load(const std::filesystem::path& path) {
  CheckpointFile f = read_checkpoint_file(path);
  auto impl = std::make_unique<Impl>();
  try {
    const auto& h = f.header;
    if (h.value("kind", "") != "think2sing-generator") throw InputError(path.string(), "not a generator checkpoint");
    impl->config = model_config_from_json(h.at("config"));
    impl->stats = norm_stats_from_json(h.at("norm"));
    impl->tokenizer = SubtitleTokenizer(h.at("vocabulary").get<std::vector<std::string>>(), impl->config.hash_buckets);
    impl->expression_names = h.at("expression_names").get<std::vector<std::string>>();
    impl->window = h.at("train").at("window").get<int>();
    impl->step = h.at("step").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), std::string("checkpoint header: ") + e.what());
  }
  if (static_cast<int>(impl->stats.motion_mean.size()) != impl->config.num_expressions + 3)
    throw InputError(path.string(), "checkpoint header: normalisation stats do not match the config");
  impl->net = model::GeneratorNet(impl->config, impl->tokenizer.num_ids());
  try {
    torch::serialize::InputArchive root, m;
    std::istringstream in(f.archive);
    root.load_from(in);
    root.read("model", m);
    impl->net->load(m);
  } catch (const c10::Error& e) {
    throw InputError(path.string(), std::string("checkpoint weights do not match the model: ") + e.what_without_backtrace());
  }
  impl->net->eval();
  impl->schedule = std::make_unique<model::DiffusionSchedule>(impl->config);
  impl->parameters = model::count_parameters(*impl->net);
  return Generator(std::move(impl));
}

MotionSequence Generator::generate(const FrameFeatures& features, const std::vector<MotionSubtitle>& subtitles,
                                   const GenerateOptions& options) const {
  torch::NoGradGuard no_grad;
  const Impl& g = *impl_;
  const ModelConfig& c = g.config;
  const int T = static_cast<int>(features.frames());
  const int E = c.num_expressions, M = E + 3;
  MotionSequence out = MotionSequence::zeros(static_cast<std::size_t>(T), static_cast<std::size_t>(E),
                                             static_cast<float>(features.fps), c.head_model);
  out.expression_names = g.expression_names;
  if (T == 0) return out;
  const std::vector<float> audio = audio_channels(features);
  const int L = std::min(g.window, T);
  std::vector<int> starts;
  for (int s = 0; s < T; s += L) starts.push_back(std::min(s, T - L));
  auto& net = const_cast<model::GeneratorNet&>(g.net);
  for (std::size_t w = 0; w < starts.size(); ++w) {
    const int s = starts[w];
    auto a = torch::empty({1, L, kAudioChannels});
    float* ap = a.data_ptr<float>();
    for (int i = 0; i < L; ++i)
      for (int j = 0; j < kAudioChannels; ++j)
        ap[i * kAudioChannels + j] = (audio[(s + i) * kAudioChannels + j] - g.stats.audio_mean[j]) / g.stats.audio_std[j];
    std::vector<std::vector<WindowSubtitle>> subs(1);
    if (c.uses_subtitles()) subs[0] = window_subtitles(subtitles, features.fps, s, L);
    auto cond = model::make_conditions(a, subs, g.tokenizer, c);
    auto gen = torch::make_generator<at::CPUGeneratorImpl>(options.seed * 1000003ull + w);
    auto noise = torch::randn({1, L, c.x_dim()}, gen);
    auto x0 = model::ddim_sample(net->denoiser, *g.schedule, cond, noise, options.steps, options.guidance);  // [1, L, X]
    torch::Tensor motion;  // [1, L, E + 3] normalised
    if (c.uses_intensity()) {
      auto range = torch::tensor(g.stats.range_mean).view({1, 84}) * 100.0;  // centimetres
      motion = net->i2m->forward(x0.narrow(2, 3, kIntensityDims).clamp(-1.0, 1.0), range);
    } else {
      motion = x0.narrow(2, 3, M);
    }
    auto x0a = x0.accessor<float, 3>();
    auto ma = motion.accessor<float, 3>();
    // a window that overlaps the previous one only writes its new frames
    const int first = w == 0 ? 0 : std::max(0, starts[w - 1] + L - s);
    for (int i = first; i < L; ++i) {
      const std::size_t f = static_cast<std::size_t>(s + i);
      for (int j = 0; j < 3; ++j) out.neck_pose[f * 3 + j] = x0a[0][i][j] * g.stats.neck_std[j] + g.stats.neck_mean[j];
      for (int j = 0; j < E; ++j)
        out.expression[f * E + j] = ma[0][i][j] * g.stats.motion_std[j] + g.stats.motion_mean[j];
      for (int j = 0; j < 3; ++j)
        out.jaw_pose[f * 3 + j] = ma[0][i][E + j] * g.stats.motion_std[E + j] + g.stats.motion_mean[E + j];
    }
  }
  return out;
}

}  // namespace t2s
