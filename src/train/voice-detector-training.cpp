#include "think2sing/train/voice-detector-training.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "think2sing/audio/feature-extractor.h"
#include "think2sing/audio/vocal-activity.h"
#include "think2sing/audio/voice-detector.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/train/voice-mixes.h"

namespace t2s {
namespace {

constexpr int kInputKernel = 5;
constexpr int kBlockKernel = 3;
const std::vector<int> kDilations = {1, 2, 4, 8, 16, 32};

// The detector as libtorch trains it; VoiceDetector runs the same layers (export_layers).
struct VoiceNetImpl : torch::nn::Module {
  explicit VoiceNetImpl(int channels) {
    input = register_module("input", torch::nn::Conv1d(torch::nn::Conv1dOptions(kVoiceInputs, channels, kInputKernel)
                                                           .padding(kInputKernel / 2)));
    for (std::size_t i = 0; i < kDilations.size(); ++i) {
      const int d = kDilations[i];
      blocks->push_back(torch::nn::Conv1d(
          torch::nn::Conv1dOptions(channels, channels, kBlockKernel).padding(d * (kBlockKernel / 2)).dilation(d)));
    }
    register_module("blocks", blocks);
    output = register_module("output", torch::nn::Conv1d(torch::nn::Conv1dOptions(channels, 1, 1)));
  }

  // x: [B, kVoiceInputs, T] -> logits [B, T]
  torch::Tensor forward(torch::Tensor x) {
    x = torch::relu(input->forward(x));                                      // [B, C, T]
    for (const auto& block : *blocks) x = x + torch::relu(block->as<torch::nn::Conv1d>()->forward(x));  // [B, C, T]
    return output->forward(x).squeeze(1);                                    // [B, T]
  }

  torch::nn::Conv1d input{nullptr}, output{nullptr};
  torch::nn::ModuleList blocks;
};
TORCH_MODULE(VoiceNet);

VoiceConv export_conv(const torch::nn::Conv1dImpl& conv) {
  VoiceConv c;
  const auto& o = conv.options;
  c.in = static_cast<int>(o.in_channels());
  c.out = static_cast<int>(o.out_channels());
  c.kernel = static_cast<int>(o.kernel_size()->at(0));
  c.dilation = static_cast<int>(o.dilation()->at(0));
  const torch::Tensor w = conv.weight.detach().contiguous().to(torch::kFloat32);  // [out, in, k]
  const torch::Tensor b = conv.bias.detach().contiguous().to(torch::kFloat32);
  c.weight.assign(w.data_ptr<float>(), w.data_ptr<float>() + w.numel());
  c.bias.assign(b.data_ptr<float>(), b.data_ptr<float>() + b.numel());
  return c;
}

std::vector<VoiceConv> export_layers(VoiceNet& net) {
  std::vector<VoiceConv> layers{export_conv(*net->input)};
  for (const auto& block : *net->blocks) layers.push_back(export_conv(*block->as<torch::nn::Conv1d>()));
  layers.push_back(export_conv(*net->output));
  return layers;
}

// The clips `pick` as a batch: inputs [B, kVoiceInputs, T], labels [B, T].
std::pair<torch::Tensor, torch::Tensor> batch(const std::vector<VoiceClip>& clips, const std::vector<std::size_t>& pick) {
  std::int64_t t = static_cast<std::int64_t>(clips[pick[0]].hops());
  for (auto i : pick) t = std::min<std::int64_t>(t, static_cast<std::int64_t>(clips[i].hops()));
  std::vector<torch::Tensor> xs, ys;
  for (auto i : pick) {
    const VoiceClip& c = clips[i];
    auto x = torch::from_blob(const_cast<float*>(c.inputs.data()), {static_cast<std::int64_t>(c.hops()), kVoiceInputs},
                              torch::kFloat32);
    auto y = torch::from_blob(const_cast<float*>(c.labels.data()), {static_cast<std::int64_t>(c.hops())}, torch::kFloat32);
    xs.push_back(x.slice(0, 0, t).t());
    ys.push_back(y.slice(0, 0, t));
  }
  return {torch::stack(xs), torch::stack(ys)};
}

double macro_f_of_spans(const std::vector<Phrase>& spans, const std::vector<std::uint8_t>& truth) {
  std::vector<std::pair<double, double>> s;
  for (const auto& p : spans) s.emplace_back(p.start, p.end);
  const std::size_t samples = truth.empty() ? 0 : (truth.size() - 1) * FeatureExtractor::kHop + 1;
  return voice_macro_f(hop_labels(samples, s), truth);
}

}  // namespace

VoiceTrainReport train_voice_detector(const VoiceTrainOptions& o, const Progress& progress) {
  const auto started = std::chrono::steady_clock::now();
  if (o.output.empty()) throw UserError("train-voice: no output file (-o)");
  torch::manual_seed(static_cast<std::uint64_t>(o.seed));
  torch::set_num_threads(o.threads);

  VoiceMaterial material;
  if (!o.corpus.empty()) add_corpus_material(material, o.corpus, o.corpus_songs, o.threads, progress.slice(0, 100, 1000));
  for (const auto& v : o.voices) add_annotated_voice(material, v);
  for (const auto& v : o.stems) add_clean_voice(material, v);
  for (const auto& b : o.instrumentals) add_instrumental(material, b);
  if (o.soundfont_bands > 0)
    add_soundfont_bands(material, o.soundfont_bands, o.clip_seconds * 2.5, o.soundfont, o.seed, o.threads,
                        progress.slice(100, 150, 1000));
  log_info("voice detector material: {} voices ({} real, shifted copies included), {} bands ({} real), {} corpus "
           "mixes, {} held-out songs",
           material.voices.size(), material.real_voices, material.bands.size(), material.real_bands, material.mixes.size(),
           material.held_out.size());
  std::vector<VoiceClip> clips =
      make_voice_clips(material, o.clips, o.clip_seconds, o.seed, o.threads, progress.slice(100, 300, 1000));
  log_info("voice detector: {} training mixes of {:.0f} s made", clips.size(), o.clip_seconds);
  const std::size_t validation = std::max<std::size_t>(1, clips.size() / 20);
  if (clips.size() <= validation) throw UserError("train-voice: --clips must be at least 2");

  VoiceNet net(o.channels);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(o.lr));
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<std::size_t> any(validation, clips.size() - 1);
  VoiceTrainReport report;
  double tail = 0.0;
  int tail_n = 0;
  const Progress train_progress = progress.slice(300, 900, 1000);
  for (int step = 0; step < o.steps; ++step) {
    const double lr = o.lr * 0.5 * (1.0 + std::cos(std::numbers::pi * step / std::max(1, o.steps)));
    for (auto& g : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
    std::vector<std::size_t> pick(static_cast<std::size_t>(o.batch_size));
    for (auto& p : pick) p = any(rng);
    auto [x, y] = batch(clips, pick);
    const torch::Tensor loss = torch::binary_cross_entropy_with_logits(net->forward(x), y);
    adam.zero_grad();
    loss.backward();
    adam.step();
    const double l = loss.item<double>();
    if (step >= o.steps - std::max(1, o.steps / 10)) {
      tail += l;
      ++tail_n;
    }
    if (step % 100 == 0) log_debug("voice detector step {}: loss {:.4f}", step, l);
    train_progress(step + 1, o.steps, fmt::format("training (loss {:.3f})", l));
  }
  report.final_loss = tail_n > 0 ? tail / tail_n : 0.0;
  {
    torch::NoGradGuard no_grad;
    double sum = 0.0;
    for (std::size_t i = 0; i < validation; ++i) {
      auto [x, y] = batch(clips, {i});
      sum += torch::binary_cross_entropy_with_logits(net->forward(x), y).item<double>();
    }
    report.validation_loss = sum / static_cast<double>(validation);
  }

  const VoiceDetector detector(export_layers(net));
  report.parameters = detector.parameters();
  // The held-out figure with the exported layers: what analyze will run.
  double f = 0.0, base = 0.0;
  for (std::size_t i = 0; i < material.held_out.size(); ++i) {
    const VoiceTrack& song = material.held_out[i];
    FeatureExtractor fe;
    fe.keep_hop_mel();
    fe.process(song.audio.data(), song.audio.size());
    fe.finish();
    const auto p = detector.probabilities(voice_detector_inputs(fe.hops(), fe.hop_mel()));
    f += macro_f_of_spans(voice_spans(p), song.sung);
    base += macro_f_of_spans(detect_phrases(fe.hops()), song.sung);
    progress.slice(900, 1000, 1000)(static_cast<std::int64_t>(i + 1), static_cast<std::int64_t>(material.held_out.size()),
                                    "held-out songs");
  }
  report.held_out_songs = static_cast<int>(material.held_out.size());
  if (report.held_out_songs > 0) {
    report.held_out_macro_f = f / report.held_out_songs;
    report.baseline_macro_f = base / report.held_out_songs;
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  nlohmann::json header = {
      {"trained_by", "think2sing train-voice"},
      {"corpus_songs", material.mixes.size()},
      {"real_voices", o.voices.size()},
      {"real_instrumentals", o.instrumentals.size()},
      {"soundfont_bands", o.soundfont_bands},
      {"soundfont", o.soundfont.filename().string()},
      {"clips", o.clips},
      {"clip_seconds", o.clip_seconds},
      {"steps", o.steps},
      {"batch_size", o.batch_size},
      {"lr", o.lr},
      {"seed", o.seed},
      {"final_loss", report.final_loss},
      {"validation_loss", report.validation_loss},
      {"held_out_songs", report.held_out_songs},
      {"held_out_macro_f", report.held_out_macro_f},
      {"baseline_macro_f", report.baseline_macro_f},
  };
  nlohmann::json names = nlohmann::json::array();
  for (const auto& v : o.voices) names.push_back(v.filename().string());
  for (const auto& v : o.stems) names.push_back(v.filename().string());
  for (const auto& b : o.instrumentals) names.push_back(b.filename().string());
  header["real_files"] = names;
  write_voice_detector(o.output, detector, header.dump());
  return report;
}

}  // namespace t2s
