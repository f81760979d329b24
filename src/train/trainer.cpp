#include "think2sing/train/trainer.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "../model/think2sing-net.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/model/checkpoint-file.h"
#include "think2sing/report/svg-chart.h"
#include "think2sing/train/training-data.h"

namespace t2s {

namespace fs = std::filesystem;
using model::Conditions;

fs::path checkpoint_path(const fs::path& run_dir) { return run_dir / "checkpoint.t2s"; }

namespace {

constexpr const char* kCheckpointKind = "think2sing-generator";
constexpr double kGradClip = 1.0;  // global gradient-norm clipping (stability without warm-up)

// One batch of windows, as tensors.
struct Batch {
  torch::Tensor audio;      // [B, L, 84] normalised
  torch::Tensor x0;         // [B, L, X]
  torch::Tensor intensity;  // [B, L, 42]
  torch::Tensor range;      // [B, 84] window min/max of dL in centimetres
  torch::Tensor motion;     // [B, L, E + 3] normalised expression + jaw
  std::vector<std::vector<WindowSubtitle>> subtitles;
};

Batch make_batch(const std::vector<TrainingClip>& clips, const std::vector<WindowRef>& refs, int L, const NormStats& st,
                 const ModelConfig& c) {
  const int64_t B = static_cast<int64_t>(refs.size());
  const int E = c.num_expressions, M = E + 3, X = c.x_dim();
  Batch b;
  b.audio = torch::empty({B, L, kAudioChannels});
  b.x0 = torch::empty({B, L, X});
  b.intensity = torch::empty({B, L, kIntensityDims});
  b.range = torch::empty({B, 84});
  b.motion = torch::empty({B, L, M});
  float* audio = b.audio.data_ptr<float>();
  float* x0 = b.x0.data_ptr<float>();
  float* inten = b.intensity.data_ptr<float>();
  float* range = b.range.data_ptr<float>();
  float* motion = b.motion.data_ptr<float>();
  for (int64_t k = 0; k < B; ++k) {
    const TrainingClip& clip = clips[refs[k].clip];
    const int s = refs[k].start;
    float* I = inten + k * L * kIntensityDims;
    window_intensity(clip, s, L, I, range + k * 84, range + k * 84 + 42);
    for (int j = 0; j < 84; ++j) range[k * 84 + j] *= 100.0f;  // metres -> centimetres
    for (int i = 0; i < L; ++i) {
      const std::size_t f = static_cast<std::size_t>(s + i);
      float* a = audio + (k * L + i) * kAudioChannels;
      for (int j = 0; j < kAudioChannels; ++j) a[j] = (clip.audio[f * kAudioChannels + j] - st.audio_mean[j]) / st.audio_std[j];
      float* mo = motion + (k * L + i) * M;
      for (int j = 0; j < M; ++j) mo[j] = (clip.motion[f * M + j] - st.motion_mean[j]) / st.motion_std[j];
      float* x = x0 + (k * L + i) * X;
      for (int j = 0; j < 3; ++j) x[j] = (clip.neck[f * 3 + j] - st.neck_mean[j]) / st.neck_std[j];
      if (c.uses_intensity())
        std::copy_n(I + i * kIntensityDims, kIntensityDims, x + 3);
      else
        std::copy_n(mo, M, x + 3);
    }
    b.subtitles.push_back(window_subtitles(clip.subtitles, clip.fps, s, L));
  }
  return b;
}

// The paper's three terms on y [B, L, C]: L2 reconstruction, velocity and acceleration. The velocity
// and acceleration terms compare the prediction's finite differences with the ground truth's (the
// form of MDM/DiffPoseTalk that the paper's printed definitions abbreviate).
std::array<torch::Tensor, 3> motion_terms(const torch::Tensor& pred, const torch::Tensor& gt) {
  auto d1 = [](const torch::Tensor& y) { return y.narrow(1, 1, y.size(1) - 1) - y.narrow(1, 0, y.size(1) - 1); };
  return {torch::mse_loss(pred, gt), torch::mse_loss(d1(pred), d1(gt)), torch::mse_loss(d1(d1(pred)), d1(d1(gt)))};
}

// Gradient-guided adaptive weights (VQGAN-style anchor rule): g_k = ||dL_k/dW|| on the parameters W
// that every term of the group shares; the reconstruction term is the anchor (lambda_recon = 1) and
// lambda_k <- 0.9 lambda_k + 0.1 clamp(g_recon / g_k, 0.1, 1) for velocity and acceleration: a term
// whose gradient on W is larger than the reconstruction's is scaled down to match it, never up
// (scaling up made the smoothness terms dominate and slowed the x0 fit).
void update_weights(const std::array<torch::Tensor, 3>& terms, const torch::Tensor& shared, double* lambda) {
  double g[3];
  for (int k = 0; k < 3; ++k) {
    auto grad = torch::autograd::grad({terms[k]}, {shared}, {}, /*retain_graph=*/true, false, /*allow_unused=*/true)[0];
    g[k] = grad.defined() ? grad.norm().item<double>() : 0.0;
  }
  lambda[0] = 1.0;
  for (int k = 1; k < 3; ++k) {
    const double target = g[k] > 1e-12 && g[0] > 1e-12 ? std::clamp(g[0] / g[k], 0.1, 1.0) : 1.0;
    lambda[k] = 0.9 * lambda[k] + 0.1 * target;
  }
}

std::string archive_bytes(model::GeneratorNet& net, torch::optim::Adam& opt) {
  torch::serialize::OutputArchive root, m, o;
  net->save(m);
  opt.save(o);
  root.write("model", m);
  root.write("optimizer", o);
  root.write("rng", at::detail::getDefaultCPUGenerator().get_state());
  std::ostringstream out;
  root.save_to(out);
  return out.str();
}

std::vector<nlohmann::json> read_metrics(const fs::path& path, int max_step) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;
    if (j.value("step", 0) <= max_step) out.push_back(std::move(j));
  }
  return out;
}

void write_metrics(const fs::path& dir, const std::vector<nlohmann::json>& metrics) {
  std::string text;
  LineSeries train{"train loss (weighted)", {}, {}}, held{"held-out x0 MSE", {}, {}};
  for (const auto& j : metrics) {
    text += j.dump() + "\n";
    if (j.contains("loss")) {
      train.x.push_back(j["step"].get<double>());
      train.y.push_back(j["loss"].get<double>());
    }
    if (j.contains("heldout_x0")) {
      held.x.push_back(j["step"].get<double>());
      held.y.push_back(j["heldout_x0"].get<double>());
    }
  }
  write_file_atomic(dir / "metrics.jsonl", text);
  write_file_atomic(dir / "loss.svg", svg_line_chart("Think2Sing training", {train, held}, "step", "loss"));
}

}  // namespace

TrainResult train_generator(const TrainOptions& opt, const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.batch_size < 1 || opt.window < 8 || opt.steps < 1 || opt.checkpoint_every < 1 || opt.log_every < 1)
    throw UserError("train: batch size >= 1, window >= 8, steps >= 1 and positive intervals are required");
  fs::create_directories(opt.output_dir);
  const ModelVariant variant = parse_variant(opt.variant);
  const fs::path ckpt = checkpoint_path(opt.output_dir);

  nlohmann::json train_json = {{"preset", opt.preset}, {"variant", opt.variant}, {"batch_size", opt.batch_size},
                               {"lr", opt.lr}, {"window", opt.window}, {"seed", opt.seed}};
  std::vector<TrainingClip> train = load_training_clips(opt.data_dir, "train", variant);
  std::vector<TrainingClip> test = load_training_clips(opt.data_dir, "test", variant);
  if (train.empty()) throw UserError("dataset '" + opt.data_dir.string() + "' has no train clips");
  if (test.empty()) {
    log_warn("dataset has no test clips: the held-out loss uses train clips");
    test = train;
  }

  ModelConfig config;
  NormStats stats;
  std::vector<std::string> words;
  double lambda[6] = {1, 1, 1, 1, 1, 1};
  int step0 = 0;
  CheckpointFile resumed;
  if (opt.resume) {
    if (!fs::exists(ckpt)) throw UserError("--resume: no checkpoint in '" + opt.output_dir.string() + "'");
    resumed = read_checkpoint_file(ckpt);
    const auto& h = resumed.header;
    if (h.value("kind", "") != kCheckpointKind) throw InputError(ckpt.string(), "not a generator checkpoint");
    try {
      for (const auto& [k, v] : train_json.items())
        if (h.at("train").at(k) != v)
          throw UserError("--resume: the checkpoint was trained with " + k + " = " + h.at("train").at(k).dump() +
                          ", not " + v.dump());
      config = model_config_from_json(h.at("config"));
      stats = norm_stats_from_json(h.at("norm"));
      words = h.at("vocabulary").get<std::vector<std::string>>();
      step0 = h.at("step").get<int>();
      auto w = h.at("adaptive_weights").get<std::vector<double>>();
      if (w.size() != 6) throw UserError("checkpoint: adaptive_weights must have 6 values");
      std::copy(w.begin(), w.end(), lambda);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(ckpt.string(), std::string("checkpoint header: ") + e.what());
    }
  } else {
    config = model_preset(opt.preset, variant, static_cast<int>(train.front().num_expressions));
    config.head_model = train.front().head_model;
    stats = compute_norm_stats(train, opt.window);
    words = SubtitleTokenizer::from_vocabulary(config.hash_buckets).words();
  }
  if (config.num_expressions != static_cast<int>(train.front().num_expressions))
    throw UserError("the dataset's head model has " + std::to_string(train.front().num_expressions) +
                    " expressions, the checkpoint " + std::to_string(config.num_expressions));
  SubtitleTokenizer tokenizer(words, config.hash_buckets);
  config.vocab_words = static_cast<int>(tokenizer.words().size());

  torch::manual_seed(step_seed(opt.seed, -1));
  model::GeneratorNet net(config, tokenizer.num_ids());
  model::DiffusionSchedule schedule(config);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(opt.lr));
  if (opt.resume) {
    try {
      torch::serialize::InputArchive root, m, o;
      std::istringstream in(resumed.archive);
      root.load_from(in);
      root.read("model", m);
      root.read("optimizer", o);
      net->load(m);
      adam.load(o);
      torch::Tensor rng;
      root.read("rng", rng);
      at::Generator gen = at::detail::getDefaultCPUGenerator();
      gen.set_state(rng);
    } catch (const c10::Error& e) {
      throw InputError(ckpt.string(), std::string("checkpoint weights do not match the model: ") + e.what_without_backtrace());
    }
  }

  TrainResult result;
  result.parameters = model::count_parameters(*net);
  result.first_step = step0;
  std::vector<nlohmann::json> metrics = opt.resume ? read_metrics(opt.output_dir / "metrics.jsonl", step0)
                                                   : std::vector<nlohmann::json>{};

  // Held-out x0 loss: fixed windows of the test split, fixed diffusion steps and noise, GT subtitles.
  const auto eval_refs = evaluation_windows(test, opt.window, opt.eval_windows);
  if (eval_refs.empty()) throw UserError("no test clip has " + std::to_string(opt.window) + " frames: lower --window");
  Batch eval = make_batch(test, eval_refs, opt.window, stats, config);
  Conditions eval_cond = model::make_conditions(eval.audio, eval.subtitles, tokenizer, config);
  const int64_t NE = static_cast<int64_t>(eval_refs.size());
  torch::manual_seed(step_seed(opt.seed, -2));
  auto eval_t = torch::randint(0, config.diffusion_steps, {NE}, torch::kLong);
  auto eval_noise = torch::randn(eval.x0.sizes());
  auto heldout = [&]() {
    torch::NoGradGuard g;
    auto x0 = net->denoiser->forward(schedule.q_sample(eval.x0, eval_t, eval_noise), eval_t, eval_cond);
    return torch::mse_loss(x0, eval.x0).item<double>();
  };
  auto save = [&](int step) {
    CheckpointFile f;
    f.header = {{"kind", kCheckpointKind}, {"format_version", kCheckpointVersion}, {"step", step},
                {"config", model_config_json(config)}, {"train", train_json}, {"norm", norm_stats_json(stats)},
                {"vocabulary", tokenizer.words()}, {"head_model", config.head_model},
                {"expression_names", train.front().expression_names}, {"fps", train.front().fps},
                {"adaptive_weights", std::vector<double>(lambda, lambda + 6)}};
    f.archive = archive_bytes(net, adam);
    write_checkpoint_file(ckpt, f);
    write_metrics(opt.output_dir, metrics);
  };
  if (step0 == 0) {
    const double h = heldout();
    result.heldout.push_back({0, h});
    metrics.push_back({{"step", 0}, {"heldout_x0", h}});
  }
  const int eval_every = opt.eval_every > 0 ? opt.eval_every : opt.checkpoint_every;
  for (int step = step0; step < opt.steps; ++step) {
    torch::manual_seed(step_seed(opt.seed, step));
    Batch b = make_batch(train, sample_windows(train, opt.window, opt.batch_size, opt.seed, step), opt.window, stats, config);
    const int64_t B = opt.batch_size;
    Conditions cond = model::make_conditions(b.audio, b.subtitles, tokenizer, config);
    cond.keep = torch::rand({B}).ge(config.subtitle_dropout);  // classifier-free guidance dropout
    auto t = torch::randint(0, config.diffusion_steps, {B}, torch::kLong);
    auto noise = torch::randn(b.x0.sizes());
    auto x0_hat = net->denoiser->forward(schedule.q_sample(b.x0, t, noise), t, cond);  // [B, L, X]
    auto terms = motion_terms(x0_hat, b.x0);
    std::array<torch::Tensor, 3> i2m_terms;
    const bool adapt = step % opt.log_every == 0;
    if (adapt) update_weights(terms, net->denoiser->initializer->output()->weight, lambda);
    auto loss = lambda[0] * terms[0] + lambda[1] * terms[1] + lambda[2] * terms[2];
    if (config.uses_intensity()) {
      auto m_hat = net->i2m->forward(b.intensity, b.range);  // GT intensities -> [B, L, E + 3]
      i2m_terms = motion_terms(m_hat, b.motion);
      if (adapt) update_weights(i2m_terms, net->i2m->named_parameters()["out.weight"], lambda + 3);
      loss = loss + lambda[3] * i2m_terms[0] + lambda[4] * i2m_terms[1] + lambda[5] * i2m_terms[2];
    }
    adam.zero_grad();
    loss.backward();
    const double grad_norm = torch::nn::utils::clip_grad_norm_(net->parameters(), kGradClip);
    adam.step();
    const double lv = loss.item<double>();
    if (!std::isfinite(lv)) throw InternalError("training diverged at step " + std::to_string(step + 1));
    result.losses.push_back(lv);
    nlohmann::json rec = {{"step", step + 1}, {"loss", lv}, {"recon", terms[0].item<double>()},
                          {"vel", terms[1].item<double>()}, {"acc", terms[2].item<double>()}, {"grad_norm", grad_norm}};
    if (config.uses_intensity()) {
      rec["i2m_recon"] = i2m_terms[0].item<double>();
      rec["i2m_vel"] = i2m_terms[1].item<double>();
      rec["i2m_acc"] = i2m_terms[2].item<double>();
    }
    if (adapt) rec["weights"] = std::vector<double>(lambda, lambda + 6);
    metrics.push_back(std::move(rec));
    const bool last = step + 1 == opt.steps;
    if ((step + 1) % eval_every == 0 || last) {
      const double h = heldout();
      result.heldout.push_back({step + 1, h});
      metrics.push_back({{"step", step + 1}, {"heldout_x0", h}});
    }
    if ((step + 1) % opt.checkpoint_every == 0 || last) save(step + 1);
    char msg[64];
    std::snprintf(msg, sizeof msg, "loss %.4f", lv);
    progress(step + 1, opt.steps, msg);
  }
  if (step0 >= opt.steps) log_warn("the checkpoint is already at step {}: nothing to train", step0);
  result.last_step = std::max(step0, opt.steps);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace t2s
