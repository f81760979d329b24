// Training windows/s and DDIM sampler frames/s of the generator, presets small and paper, on
// synthetic inputs (window 120 frames, 4 subtitles per window). Figures, not tests.
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include "model/think2sing-net.h"
#include "think2sing/model/subtitle-tokenizer.h"

namespace {

using namespace t2s;

struct Setup {
  ModelConfig config;
  SubtitleTokenizer tokenizer = SubtitleTokenizer::from_vocabulary(64);
  model::GeneratorNet net{nullptr};
  model::Conditions cond;
  Setup(const std::string& preset, int B, int L) {
    torch::manual_seed(0);
    config = model_preset(preset, ModelVariant::kFull, 52);
    net = model::GeneratorNet(config, tokenizer.num_ids());
    std::vector<std::vector<WindowSubtitle>> subs(B);
    for (auto& w : subs) {
      w.push_back({Region::kEyebrows, 10, 50, 5, 50, "raise slightly"});
      w.push_back({Region::kEyes, 20, 60, 20, 60, "The eyes squint."});
      w.push_back({Region::kMouth, 0, 90, -10, 90, "smile with parted lips strongly"});
      w.push_back({Region::kNeck, 30, 120, 30, 130, "The head sways to the rhythm"});
    }
    cond = model::make_conditions(torch::randn({B, L, config.audio_channels()}), subs, tokenizer, config);
  }
};

void BM_TrainStep(benchmark::State& state, const char* preset) {
  const int B = 8, L = 120;
  Setup s(preset, B, L);
  model::DiffusionSchedule schedule(s.config);
  torch::optim::Adam adam(s.net->parameters(), torch::optim::AdamOptions(4e-4));
  auto x0 = torch::randn({B, L, s.config.x_dim()});
  auto motion = torch::randn({B, L, s.config.num_expressions + 3});
  for (auto _ : state) {
    auto t = torch::randint(0, s.config.diffusion_steps, {B}, torch::kLong);
    auto pred = s.net->denoiser->forward(schedule.q_sample(x0, t, torch::randn_like(x0)), t, s.cond);
    // arch 2: the denoiser's intensities, as in training (Intensity2Motion takes them alone)
    auto m = s.net->i2m->forward(pred.narrow(2, 3, s.config.intensity_dims()));
    auto loss = torch::mse_loss(pred, x0) + torch::mse_loss(m, motion);
    adam.zero_grad();
    loss.backward();
    adam.step();
  }
  state.counters["windows/s"] = benchmark::Counter(static_cast<double>(B) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["params"] = static_cast<double>(model::count_parameters(*s.net));
}

void BM_Sampler(benchmark::State& state, const char* preset) {
  const int L = 120;
  Setup s(preset, 1, L);
  model::DiffusionSchedule schedule(s.config);
  auto noise = torch::randn({1, L, s.config.x_dim()});
  for (auto _ : state) {
    auto x0 = model::ddim_sample(s.net->denoiser, schedule, s.cond, noise, 20, {2.0, 2.0, 2.0, 2.0});
    benchmark::DoNotOptimize(x0.data_ptr<float>());
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(L) * state.iterations(), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_TrainStep, small, "small")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_TrainStep, paper, "paper")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Sampler, small_20steps_cfg, "small")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_Sampler, paper_20steps_cfg, "paper")->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
