#include "think2sing/train/trainer.h"

#include <torch/torch.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "../model/compute-device.h"
#include "../model/think2sing-net.h"
#include "process-group.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/head/head-model.h"
#include "think2sing/annotate/vocabulary.h"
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
  torch::Tensor intensity;  // [B, L, P] (P = 42 arch 1, 84 arch 2)
  torch::Tensor range;      // [B, 84] window min/max of dL in centimetres (arch 1; undefined for arch 2)
  torch::Tensor motion;     // [B, L, E + 3] normalised expression + jaw
  std::vector<std::vector<WindowSubtitle>> subtitles;
  void to(const torch::Device& device) {
    if (device.is_cpu()) return;
    for (torch::Tensor* t : {&audio, &x0, &intensity, &range, &motion})
      if (t->defined()) *t = t->to(device);
  }
};

// How a training batch rewords its subtitles (arch 2): every use of a subtitle shows the text encoder
// another synonym of the same meaning. The wording of subtitle j of the window in global row g is a
// function of (seed, g, j) alone, so workers of a distributed run word their rows as one process would.
struct Rephrase {
  std::uint64_t seed = 0;  // of the step
  std::int64_t row0 = 0;   // global row of refs[0]
};

// rephrase: nullptr = the subtitles as annotated (evaluation, arch 1).
Batch make_batch(const std::vector<TrainingClip>& clips, const std::vector<WindowRef>& refs, int L, const NormStats& st,
                 const ModelConfig& c, const Rephrase* rephrase = nullptr) {
  const int64_t B = static_cast<int64_t>(refs.size());
  const int E = c.num_expressions, M = E + 3, X = c.x_dim(), P = c.intensity_dims(), C = c.audio_channels();
  const bool signed_proxy = c.arch >= 2;
  Batch b;
  b.audio = torch::empty({B, L, C});
  b.x0 = torch::empty({B, L, X});
  b.intensity = torch::empty({B, L, P});
  if (!signed_proxy) b.range = torch::empty({B, 84});
  b.motion = torch::empty({B, L, M});
  float* audio = b.audio.data_ptr<float>();
  float* x0 = b.x0.data_ptr<float>();
  float* inten = b.intensity.data_ptr<float>();
  float* range = signed_proxy ? nullptr : b.range.data_ptr<float>();
  float* motion = b.motion.data_ptr<float>();
  for (int64_t k = 0; k < B; ++k) {
    const TrainingClip& clip = clips[refs[k].clip];
    const int s = refs[k].start;
    float* I = inten + k * L * P;
    if (signed_proxy) {
      if (clip.displacement.empty())
        throw InputError(clip.name, "the dataset has no signed displacements (intensity.npz 'displacement'): rebuild it with `dataset build`");
      window_signed_intensity(clip, s, L, st.intensity_scale, I);
    } else {
      window_intensity(clip, s, L, I, range + k * 84, range + k * 84 + 42);
      for (int j = 0; j < 84; ++j) range[k * 84 + j] *= 100.0f;  // metres -> centimetres
    }
    for (int i = 0; i < L; ++i) {
      const std::size_t f = static_cast<std::size_t>(s + i);
      float* a = audio + (k * L + i) * C;
      for (int j = 0; j < C; ++j) a[j] = (clip.audio[f * kInputChannels + j] - st.audio_mean[j]) / st.audio_std[j];
      float* mo = motion + (k * L + i) * M;
      for (int j = 0; j < M; ++j) mo[j] = (clip.motion[f * M + j] - st.motion_mean[j]) / st.motion_std[j];
      float* x = x0 + (k * L + i) * X;
      for (int j = 0; j < 3; ++j) x[j] = (clip.neck[f * 3 + j] - st.neck_mean[j]) / st.neck_std[j];
      if (c.uses_intensity())
        std::copy_n(I + i * P, P, x + 3);
      else
        std::copy_n(mo, M, x + 3);
    }
    b.subtitles.push_back(window_subtitles(clip.subtitles, clip.fps, s, L));
    if (rephrase) {
      std::int64_t j = 0;
      for (WindowSubtitle& w : b.subtitles.back())
        if (auto meaning = parse_meaning(w.region, w.text))
          w.text = describe(*meaning, step_seed(rephrase->seed + static_cast<std::uint64_t>(rephrase->row0 + k), j++));
    }
  }
  return b;
}

// motion_terms averaged over channel groups [begin, end) of the last dimension: each group weighs the
// same, however many channels it has (arch 2: the neck's 3 channels against 20-40 per face region).
std::array<torch::Tensor, 3> grouped_terms(const torch::Tensor& pred, const torch::Tensor& gt,
                                           const std::vector<std::pair<int64_t, int64_t>>& groups);

// The x0 channel groups of an arch-2 intensity model: neck, eyebrows, eyes, mouth.
std::vector<std::pair<int64_t, int64_t>> region_groups(const ModelConfig& c) {
  std::vector<std::pair<int64_t, int64_t>> g = {{0, kNeckDims}};
  int64_t k = kNeckDims;
  for (int r = 0; r < 3; ++r) {
    g.push_back({k, k + c.region_intensity_dims(r)});
    k += c.region_intensity_dims(r);
  }
  return g;
}

// The paper's three terms on y [B, L, C]: L2 reconstruction, velocity and acceleration. The velocity
// and acceleration terms compare the prediction's finite differences with the ground truth's (the
// form of MDM/DiffPoseTalk that the paper's printed definitions abbreviate).
std::array<torch::Tensor, 3> motion_terms(const torch::Tensor& pred, const torch::Tensor& gt) {
  auto d1 = [](const torch::Tensor& y) { return y.narrow(1, 1, y.size(1) - 1) - y.narrow(1, 0, y.size(1) - 1); };
  return {torch::mse_loss(pred, gt), torch::mse_loss(d1(pred), d1(gt)), torch::mse_loss(d1(d1(pred)), d1(d1(gt)))};
}

// motion_terms with channel c of the last dimension weighted by weight[c] (a mean over the weights).
std::array<torch::Tensor, 3> weighted_terms(const torch::Tensor& pred, const torch::Tensor& gt, const torch::Tensor& weight) {
  auto d1 = [](const torch::Tensor& y) { return y.narrow(1, 1, y.size(1) - 1) - y.narrow(1, 0, y.size(1) - 1); };
  const auto norm = weight.mean();
  auto term = [&](const torch::Tensor& a, const torch::Tensor& b) { return ((a - b).pow(2) * weight).mean() / norm; };
  return {term(pred, gt), term(d1(pred), d1(gt)), term(d1(d1(pred)), d1(d1(gt)))};
}

std::array<torch::Tensor, 3> grouped_terms(const torch::Tensor& pred, const torch::Tensor& gt,
                                           const std::vector<std::pair<int64_t, int64_t>>& groups) {
  std::array<torch::Tensor, 3> sum;
  for (const auto& [a, b] : groups) {
    auto t = motion_terms(pred.narrow(-1, a, b - a), gt.narrow(-1, a, b - a));
    for (int k = 0; k < 3; ++k) sum[k] = sum[k].defined() ? sum[k] + t[k] : t[k];
  }
  for (auto& x : sum) x = x / static_cast<double>(groups.size());
  return sum;
}

// The lip vertices' displacement per unit of each normalised motion channel (expression, then the
// jaw's axis-angle), linearised at the training split's mean motion by central differences through
// the head model: [E + 3, 3 * lips], metres. (The expressions are linear; the jaw is a rotation.)
torch::Tensor lip_jacobian(const HeadModel& head, const NormStats& stats, int E) {
  const std::vector<int>& lips = head.region(HeadRegion::kLips);
  const auto L = static_cast<int64_t>(lips.size());
  std::vector<float> expression(stats.motion_mean.begin(), stats.motion_mean.begin() + E);
  HeadPose pose;
  for (int j = 0; j < 3; ++j) pose.jaw[j] = stats.motion_mean[E + j];
  std::vector<float> plus(head.num_vertices() * 3), minus(head.num_vertices() * 3);
  auto J = torch::zeros({E + 3, 3 * L});
  auto ja = J.accessor<float, 2>();
  for (int d = 0; d < E + 3; ++d) {
    const float h = 0.5f * std::max(stats.motion_std[d], 1e-4f);
    auto evaluate = [&](float delta, std::vector<float>& out) {
      std::vector<float> e = expression;
      HeadPose p = pose;
      if (d < E) e[d] += delta;
      else p.jaw[d - E] += delta;
      head.vertices(p, e.data(), e.size(), nullptr, 0, out.data());
    };
    evaluate(h, plus);
    evaluate(-h, minus);
    for (int64_t v = 0; v < L; ++v)
      for (int c = 0; c < 3; ++c) {
        const auto i = static_cast<std::size_t>(lips[v]) * 3 + c;
        ja[d][v * 3 + c] = (plus[i] - minus[i]) / (2.0f * h) * stats.motion_std[d];
      }
  }
  return J;
}

// Gradient-guided adaptive weights (VQGAN-style anchor rule): g_k = ||dL_k/dW|| on the parameters W
// that every term of the group shares; the reconstruction term is the anchor (lambda_recon = 1) and
// lambda_k <- 0.9 lambda_k + 0.1 clamp(g_recon / g_k, 0.1, 1) for velocity and acceleration: a term
// whose gradient on W is larger than the reconstruction's is scaled down to match it, never up
// (scaling up made the smoothness terms dominate and slowed the x0 fit).
// Distributed (`pg`): the norms are those of the gradients averaged over the workers.
void update_weights(const std::array<torch::Tensor, 3>& terms, const torch::Tensor& shared, double* lambda,
                    train::ProcessGroup* pg) {
  double g[3];
  std::array<torch::Tensor, 3> grads;
  for (int k = 0; k < 3; ++k)
    grads[k] = torch::autograd::grad({terms[k]}, {shared}, {}, /*retain_graph=*/true, false, /*allow_unused=*/true)[0];
  if (pg) {
    for (auto& grad : grads)
      if (!grad.defined()) grad = torch::zeros_like(shared);
    pg->allreduce_mean({grads.begin(), grads.end()});
  }
  for (int k = 0; k < 3; ++k) g[k] = grads[k].defined() ? grads[k].norm().item<double>() : 0.0;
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
  model::write_plugged_encoders(root, net->plugged());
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

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Identifies a plugged encoder file in the train header ("crc32:XXXXXXXX/BYTES").
std::string script_id(const std::string& bytes) {
  const uLong crc = crc32_z(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), bytes.size());
  char buf[64];
  std::snprintf(buf, sizeof buf, "crc32:%08lx/%zu", static_cast<unsigned long>(crc), bytes.size());
  return buf;
}

// The checkpoint to resume from: rank 0 reads it and every rank gets the same bytes, or the same
// error (so that all workers fail alike, with one exit status).
CheckpointFile read_resume_checkpoint(const fs::path& ckpt, const fs::path& dir, train::ProcessGroup* pg) {
  auto read = [&] {
    if (!fs::exists(ckpt)) throw UserError("--resume: no checkpoint in '" + dir.string() + "'");
    return read_checkpoint_file(ckpt);
  };
  if (!pg) return read();
  std::string payload;
  std::exception_ptr failure;
  if (pg->rank() == 0) {
    try {
      CheckpointFile f = read();
      const std::string h = f.header.dump();
      payload = "ok" + std::to_string(h.size()) + "\n" + h + f.archive;
    } catch (const UserError& e) {
      failure = std::current_exception();
      payload = std::string("eU") + e.what();
    } catch (const std::exception& e) {
      failure = std::current_exception();
      payload = std::string("eI") + e.what();
    }
  }
  pg->broadcast_bytes(payload);
  if (failure) std::rethrow_exception(failure);
  if (payload.rfind("eU", 0) == 0) throw UserError(payload.substr(2));
  if (payload.rfind("eI", 0) == 0) throw InternalError(payload.substr(2));
  const std::size_t nl = payload.find('\n');
  const std::size_t n = std::stoull(payload.substr(2, nl - 2));
  CheckpointFile f;
  f.header = nlohmann::json::parse(payload.substr(nl + 1, n));
  f.archive = payload.substr(nl + 1 + n);
  return f;
}

}  // namespace

double learning_rate(const TrainOptions& opt, int step) {
  if (opt.lr_schedule == "constant") return opt.lr;
  if (opt.lr_schedule != "cosine") throw UserError("train: unknown learning-rate schedule '" + opt.lr_schedule + "'");
  const double f = std::clamp(static_cast<double>(step) / std::max(1, opt.steps), 0.0, 1.0);
  return opt.lr * (opt.lr_final + (1.0 - opt.lr_final) * 0.5 * (1.0 + std::cos(std::acos(-1.0) * f)));
}

TrainResult train_generator(const TrainOptions& opt, const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.batch_size < 1 || opt.window < 8 || opt.steps < 1 || opt.checkpoint_every < 1 || opt.log_every < 1)
    throw UserError("train: batch size >= 1, window >= 8, steps >= 1 and positive intervals are required");
  learning_rate(opt, 0);  // an unknown schedule fails here, before the data is loaded
  const DistributedEnv& env = opt.distributed;
  if (env.world_size < 1 || env.rank < 0 || env.rank >= env.world_size)
    throw UserError("train: rank " + std::to_string(env.rank) + " of " + std::to_string(env.world_size) + " workers");
  const int world = env.world_size;
  const bool lead = env.rank == 0;  // writes the outputs and reports progress
  const torch::Device device = model::resolve_device(opt.device, env.local_rank);
  std::unique_ptr<train::ProcessGroup> pg;
  if (env.distributed()) pg = std::make_unique<train::ProcessGroup>(env, device);
  if (lead) fs::create_directories(opt.output_dir);
  const ModelVariant variant = parse_variant(opt.variant);
  const fs::path ckpt = checkpoint_path(opt.output_dir);

  nlohmann::json train_json = {{"preset", opt.preset}, {"variant", opt.variant}, {"batch_size", opt.batch_size},
                               {"lr", opt.lr}, {"window", opt.window}, {"seed", opt.seed}};
  if (world > 1) train_json["world_size"] = world;  // absent = 1 (checkpoints of one process)
  if (opt.own_intensity_share != 0.5) train_json["own_intensity_share"] = opt.own_intensity_share;  // absent = 0.5
  if (opt.jaw_weight != 1.0) train_json["jaw_weight"] = opt.jaw_weight;  // absent = 1
  if (opt.lip_weight != 0.0) train_json["lip_weight"] = opt.lip_weight;  // absent = 0
  if (opt.lr_schedule != "constant") {  // absent = constant (checkpoints before the schedules)
    train_json["lr_schedule"] = opt.lr_schedule;
    train_json["lr_final"] = opt.lr_final;
  }
  std::string audio_script, text_script;
  if (!opt.audio_encoder.empty()) {
    audio_script = read_bytes(opt.audio_encoder);
    train_json["audio_encoder"] = script_id(audio_script);
  }
  if (!opt.text_encoder.empty()) {
    text_script = read_bytes(opt.text_encoder);
    train_json["text_encoder"] = script_id(text_script);
  }
  std::vector<TrainingClip> train = load_training_clips(opt.data_dir, "train", variant);
  std::vector<TrainingClip> test = load_training_clips(opt.data_dir, "test", variant);
  if (train.empty()) throw UserError("dataset '" + opt.data_dir.string() + "' has no train clips");
  if (test.empty()) {
    if (lead) log_warn("dataset has no test clips: the held-out loss uses train clips");
    test = train;
  }

  ModelConfig config;
  NormStats stats;
  std::vector<std::string> words;
  double lambda[6] = {1, 1, 1, 1, 1, 1};
  int step0 = 0;
  CheckpointFile resumed;
  bool stats_gained = false;  // a resumed checkpoint's normalisation stats gained a figure of the same split
  model::PluggedEncoders plugged;
  torch::serialize::InputArchive resumed_archive;
  if (opt.resume) {
    resumed = read_resume_checkpoint(ckpt, opt.output_dir, pg.get());
    const auto& h = resumed.header;
    if (h.value("kind", "") != kCheckpointKind) throw InputError(ckpt.string(), "not a generator checkpoint");
    try {
      const auto& ht = h.at("train");
      // values a checkpoint (and train_json) may lack: world_size (1), the plugged encoders (none),
      // the schedule (constant), the own-intensity share (0.5), the jaw weight (1), the lip weight (0)
      auto absent = [](const std::string& k) -> nlohmann::json {
        if (k == "world_size") return 1;
        if (k == "audio_encoder" || k == "text_encoder") return "none";
        if (k == "lr_schedule") return "constant";
        if (k == "own_intensity_share") return 0.5;
        if (k == "jaw_weight") return 1.0;
        if (k == "lip_weight") return 0.0;
        return nullptr;
      };
      auto stored = [&](const std::string& k) -> nlohmann::json {
        if (ht.contains(k) || absent(k).is_null()) return ht.at(k);  // throws: a required value is missing
        return absent(k);
      };
      auto asked = [&](const std::string& k) { return train_json.contains(k) ? train_json.at(k) : absent(k); };
      // every setting either side has, but lr_final (below), where the run started from, and the
      // encoders (resuming without their flags keeps the checkpoint's)
      std::vector<std::string> keys;
      for (const auto& [k, v] : train_json.items()) keys.push_back(k);
      for (const auto& [k, v] : ht.items())
        if (!train_json.contains(k)) keys.push_back(k);
      for (const std::string& k : keys) {
        if (k == "lr_final" || k == "init_from" || k == "world_size" ||
            (!train_json.contains(k) && (k == "audio_encoder" || k == "text_encoder")))
          continue;
        if (stored(k) != asked(k))
          throw UserError("--resume: the checkpoint was trained with " + k + " = " + stored(k).dump() + ", not " +
                          asked(k).dump());
      }
      if (stored("world_size") != world)
        throw UserError("--resume: the checkpoint was trained with world_size = " + stored("world_size").dump() +
                        ", not " + std::to_string(world));
      if (train_json.contains("lr_final") && stored("lr_final") != train_json["lr_final"])
        throw UserError("--resume: the checkpoint was trained with lr_final = " + stored("lr_final").dump() + ", not " +
                        train_json["lr_final"].dump());
      for (const char* k : {"audio_encoder", "text_encoder", "init_from"})  // resuming without the flag keeps the checkpoint's
        if (ht.contains(k)) train_json[k] = ht.at(k);
      config = model_config_from_json(h.at("config"));
      stats = norm_stats_from_json(h.at("norm"));
      if (stats.neck_p99.empty()) {  // a checkpoint from before it: the same split's (saved even with nothing to train)
        stats.neck_p99 = neck_p99(train);
        stats_gained = true;
      }
      words = h.at("vocabulary").get<std::vector<std::string>>();
      step0 = checkpoint_header_int(resumed, "/step", ckpt);
      auto w = h.at("adaptive_weights").get<std::vector<double>>();
      if (w.size() != 6) throw UserError("checkpoint: adaptive_weights must have 6 values");
      std::copy(w.begin(), w.end(), lambda);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(ckpt.string(), std::string("checkpoint header: ") + e.what());
    }
    try {
      std::istringstream in(resumed.archive);
      resumed_archive.load_from(in, device);
    } catch (const c10::Error& e) {
      throw InputError(ckpt.string(), std::string("checkpoint archive: ") + e.what_without_backtrace());
    }
    plugged = model::read_plugged_encoders(resumed_archive, config.audio_encoder_dim, config.text_encoder_dim,
                                           config.text_max_tokens, ckpt.string());
  } else {
    config = model_preset(opt.preset, variant, static_cast<int>(train.front().num_expressions));
    config.head_model = train.front().head_model;
    stats = compute_norm_stats(train, opt.window);
    words = SubtitleTokenizer::from_vocabulary(config.hash_buckets).words();
    if (!audio_script.empty()) {
      plugged.audio = model::load_audio_script(std::move(audio_script), opt.audio_encoder.string());
      config.audio_encoder_dim = static_cast<int>(plugged.audio.out_dim);
    }
    if (!text_script.empty()) {
      plugged.text = model::load_text_script(std::move(text_script), opt.text_encoder.string(), config.text_max_tokens);
      config.text_encoder_dim = static_cast<int>(plugged.text.out_dim);
    }
  }
  CheckpointFile init;
  if (!opt.init_from.empty()) {
    if (opt.resume) throw UserError("--init-from starts a new run from a model's weights; --resume continues this run");
    if (!fs::exists(opt.init_from)) throw UserError("--init-from: no such file '" + opt.init_from.string() + "'");
    init = read_resume_checkpoint(opt.init_from, opt.init_from.parent_path(), pg.get());
    const auto& h = init.header;
    if (h.value("kind", "") != kCheckpointKind) throw InputError(opt.init_from.string(), "not a generator checkpoint");
    try {
      const std::string was = h.at("train").value("variant", std::string("full")),
                        size = h.at("train").value("preset", std::string("small"));
      if (was != opt.variant || size != opt.preset)
        throw UserError("--init-from: '" + opt.init_from.string() + "' is a " + size + " " + was + " model, not " +
                        opt.preset + " " + opt.variant);
      if (!audio_script.empty() || !text_script.empty() || h.at("train").contains("audio_encoder") ||
          h.at("train").contains("text_encoder"))
        throw UserError("--init-from: plugged encoders are not supported");
      config = model_config_from_json(h.at("config"));
      stats = norm_stats_from_json(h.at("norm"));
      words = h.at("vocabulary").get<std::vector<std::string>>();
      train_json["init_from"] = {{"file", opt.init_from.string()}, {"step", h.value("step", 0)}};
    } catch (const nlohmann::json::exception& e) {
      throw InputError(opt.init_from.string(), std::string("checkpoint header: ") + e.what());
    }
  }
  if (config.num_expressions != static_cast<int>(train.front().num_expressions))
    throw UserError("the dataset's head model has " + std::to_string(train.front().num_expressions) +
                    " expressions, the checkpoint " + std::to_string(config.num_expressions));
  SubtitleTokenizer tokenizer(words, config.hash_buckets);
  config.vocab_words = static_cast<int>(tokenizer.words().size());

  torch::manual_seed(step_seed(opt.seed, -1));
  model::GeneratorNet net(config, tokenizer.num_ids(), plugged);
  torch::Tensor lips;  // [E + 3, 3 * lips] for --lip-weight
  if (opt.lip_weight > 0.0 && config.uses_intensity() && config.arch >= 2)
    lips = lip_jacobian(*load_head_model(config.head_model), stats, config.num_expressions).to(device);
  model::move_to(net, device);
  model::DiffusionSchedule schedule(config);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(opt.lr));
  if (opt.resume) {
    try {
      torch::serialize::InputArchive m, o;
      resumed_archive.read("model", m);
      resumed_archive.read("optimizer", o);
      net->load(m);
      adam.load(o);
      torch::Tensor rng;
      resumed_archive.read("rng", rng);
      at::Generator gen = at::detail::getDefaultCPUGenerator();
      gen.set_state(rng.cpu());
    } catch (const c10::Error& e) {
      throw InputError(ckpt.string(), std::string("checkpoint weights do not match the model: ") + e.what_without_backtrace());
    }
  }
  if (!opt.init_from.empty()) {
    try {
      std::istringstream in(init.archive);
      torch::serialize::InputArchive archive, m;
      archive.load_from(in, device);
      archive.read("model", m);
      net->load(m);
    } catch (const c10::Error& e) {
      throw InputError(opt.init_from.string(), std::string("checkpoint weights do not load: ") + e.what_without_backtrace());
    }
  }
  if (pg) {  // every worker starts from rank 0's weights (Adam state: the same checkpoint bytes)
    std::vector<torch::Tensor> state = net->parameters();
    for (const auto& b : net->buffers()) state.push_back(b);
    pg->broadcast(state);
  }

  TrainResult result;
  result.parameters = model::count_parameters(*net);
  result.first_step = step0;
  std::vector<nlohmann::json> metrics = opt.resume && lead ? read_metrics(opt.output_dir / "metrics.jsonl", step0)
                                                           : std::vector<nlohmann::json>{};

  // Held-out x0 loss (rank 0): fixed windows of the test split, fixed diffusion steps and noise, GT subtitles.
  const auto eval_refs = evaluation_windows(test, opt.window, opt.eval_windows);
  if (eval_refs.empty()) throw UserError("no test clip has " + std::to_string(opt.window) + " frames: lower --window");
  Batch eval = make_batch(test, eval_refs, opt.window, stats, config);
  Conditions eval_cond = model::to_device(model::make_conditions(eval.audio, eval.subtitles, tokenizer, config), device);
  eval.to(device);
  const int64_t NE = static_cast<int64_t>(eval_refs.size());
  torch::manual_seed(step_seed(opt.seed, -2));
  auto eval_t = torch::randint(0, config.diffusion_steps, {NE}, torch::kLong).to(device);
  auto eval_noise = torch::randn(eval.x0.sizes()).to(device);
  if (!config.uses_diffusion()) eval_t.zero_();
  // The denoiser's motion input: x_t of the forward process, or zeros for the regression baseline.
  auto model_input = [&](const torch::Tensor& x0, const torch::Tensor& t, const torch::Tensor& noise) {
    return config.uses_diffusion() ? schedule.q_sample(x0, t, noise) : torch::zeros_like(x0);
  };
  auto heldout = [&]() {
    torch::NoGradGuard g;
    auto x0 = net->denoiser->forward(model_input(eval.x0, eval_t, eval_noise), eval_t, eval_cond);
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
  if (step0 == 0 && lead) {
    const double h = heldout();
    result.heldout.push_back({0, h});
    metrics.push_back({{"step", 0}, {"heldout_x0", h}});
  }
  const int eval_every = opt.eval_every > 0 ? opt.eval_every : opt.checkpoint_every;
  const int64_t B = opt.batch_size, G = B * world, row0 = B * env.rank;  // this rank's rows of the global batch
  auto mine = [&](const torch::Tensor& t) { return world > 1 ? t.narrow(0, row0, B) : t; };
  for (int step = step0; step < opt.steps; ++step) {
    torch::manual_seed(step_seed(opt.seed, step));
    auto refs = sample_windows(train, opt.window, static_cast<int>(G), opt.seed, step);  // the global batch
    if (world > 1) refs = std::vector<WindowRef>(refs.begin() + row0, refs.begin() + row0 + B);
    const Rephrase rephrase{step_seed(opt.seed ^ 0x5EEDu, step), world > 1 ? row0 : 0};
    Batch b = make_batch(train, refs, opt.window, stats, config, config.arch >= 2 ? &rephrase : nullptr);
    const double rate = learning_rate(opt, step);
    for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(rate);
    Conditions cond = model::make_conditions(b.audio, b.subtitles, tokenizer, config);
    // every random tensor is drawn for the global batch on the CPU (world = 1: exactly the batch)
    // classifier-free guidance dropout: every region of a window at once, and (arch 2) each region alone
    auto keep = torch::rand({G}).ge(config.subtitle_dropout).unsqueeze(1).expand({G, 4});
    if (config.arch >= 2) keep = keep.logical_and(torch::rand({G, 4}).ge(config.region_dropout));
    cond.keep = mine(keep.contiguous());
    auto t = mine(torch::randint(0, config.diffusion_steps, {G}, torch::kLong)).to(device);
    auto noise = mine(torch::randn({G, b.x0.size(1), b.x0.size(2)})).to(device);
    cond = model::to_device(cond, device);
    b.to(device);
    if (!config.uses_diffusion()) t.zero_();
    auto x0_hat = net->denoiser->forward(model_input(b.x0, t, noise), t, cond);  // [B, L, X]
    // arch 2 intensity models: each region (neck, eyebrows, eyes, mouth) weighs alike
    auto terms = config.arch >= 2 && config.uses_intensity() ? grouped_terms(x0_hat, b.x0, region_groups(config))
                                                             : motion_terms(x0_hat, b.x0);
    std::array<torch::Tensor, 3> i2m_terms;
    const bool adapt = step % opt.log_every == 0;
    if (adapt) update_weights(terms, net->denoiser->initializer->output()->weight, lambda, pg.get());
    auto loss = lambda[0] * terms[0] + lambda[1] * terms[1] + lambda[2] * terms[2];
    if (config.uses_intensity()) {
      auto m_hat = net->i2m->forward(b.intensity, b.range);  // GT intensities -> [B, L, E + 3]
      // the jaw's opening (the first jaw channel) weighted by --jaw-weight (1: every channel alike)
      auto channel_weight = torch::ones({m_hat.size(2)}, m_hat.options());
      channel_weight.narrow(0, m_hat.size(2) - 3, 1).fill_(opt.jaw_weight);
      auto terms_of = [&](const torch::Tensor& p) {
        return opt.jaw_weight == 1.0 ? motion_terms(p, b.motion) : weighted_terms(p, b.motion, channel_weight);
      };
      i2m_terms = terms_of(m_hat);
      if (config.arch >= 2) {
        // and on the denoiser's own intensities, with the gradient flowing back into the denoiser: the
        // semantic gradient that makes the predicted intensities ones that map to the right motion
        auto m_pred = net->i2m->forward(x0_hat.narrow(2, kNeckDims, config.intensity_dims()));
        auto pred_terms = terms_of(m_pred);
        if (lips.defined()) {
          // the lips' error through the head model, against the GT lips' spread around the mean pose
          const auto scale = b.motion.matmul(lips).pow(2).mean().detach().clamp_min(1e-12);
          pred_terms[0] = pred_terms[0] + opt.lip_weight * (m_pred - b.motion).matmul(lips).pow(2).mean() / scale;
        }
        const double own = opt.own_intensity_share;
        for (int k = 0; k < 3; ++k) i2m_terms[k] = (1.0 - own) * i2m_terms[k] + own * pred_terms[k];
      }
      if (adapt) update_weights(i2m_terms, net->i2m->named_parameters()["out.weight"], lambda + 3, pg.get());
      loss = loss + lambda[3] * i2m_terms[0] + lambda[4] * i2m_terms[1] + lambda[5] * i2m_terms[2];
    }
    adam.zero_grad();
    loss.backward();
    if (pg) pg->allreduce_gradients(net->parameters());  // before clipping: it sees the global gradient
    const double grad_norm = torch::nn::utils::clip_grad_norm_(net->parameters(), kGradClip);
    adam.step();
    // logged values: [loss, recon, vel, acc, i2m_recon, i2m_vel, i2m_acc], averaged over the workers
    double logged[7] = {};
    if (pg) {
      std::vector<torch::Tensor> v = {loss.detach(), terms[0].detach(), terms[1].detach(), terms[2].detach()};
      if (config.uses_intensity())
        for (const auto& x : i2m_terms) v.push_back(x.detach());
      auto all = torch::stack(v).to(torch::kFloat32);
      pg->allreduce_mean({all});
      auto a = all.cpu();
      for (int64_t k = 0; k < a.size(0); ++k) logged[k] = static_cast<double>(a[k].item<float>());
    } else {
      logged[0] = loss.item<double>();
      for (int k = 0; k < 3; ++k) logged[1 + k] = terms[k].item<double>();
      if (config.uses_intensity())
        for (int k = 0; k < 3; ++k) logged[4 + k] = i2m_terms[k].item<double>();
    }
    const double lv = logged[0];
    if (!std::isfinite(lv)) throw InternalError("training diverged at step " + std::to_string(step + 1));
    result.losses.push_back(lv);
    const bool last = step + 1 == opt.steps;
    if (lead) {
      nlohmann::json rec = {{"step", step + 1}, {"loss", lv}, {"recon", logged[1]},
                            {"vel", logged[2]}, {"acc", logged[3]}, {"grad_norm", grad_norm}};
      if (opt.lr_schedule != "constant") rec["lr"] = rate;
      if (config.uses_intensity()) {
        rec["i2m_recon"] = logged[4];
        rec["i2m_vel"] = logged[5];
        rec["i2m_acc"] = logged[6];
      }
      if (adapt) rec["weights"] = std::vector<double>(lambda, lambda + 6);
      metrics.push_back(std::move(rec));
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
  }
  if (step0 >= opt.steps && lead) {
    log_warn("the checkpoint is already at step {}: nothing to train", step0);
    if (stats_gained) {
      save(step0);
      log_info("its normalisation stats gained the training split's neck p99");
    }
  }
  if (pg) pg->barrier();  // a worker ends once rank 0 has written the last checkpoint
  result.last_step = std::max(step0, opt.steps);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace t2s
