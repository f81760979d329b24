// Issue 7 (integration): pretrained TorchScript encoders plugged into training. Modules made here in
// C++ (torch::jit::Module + define), saved as .pt, trained with for a few steps; the checkpoint holds
// their bytes (the .pt files can go), keeps them frozen, resumes, and the Generator makes motion.
#include <gtest/gtest.h>

#include <torch/script.h>
#include <torch/torch.h>

#include <cmath>
#include <sstream>

#include "test-support.h"
#include "think2sing/audio/frame-features.h"
#include "think2sing/core/error.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/model/checkpoint-file.h"
#include "think2sing/model/generator.h"
#include "think2sing/train/trainer.h"
#include "train-corpus.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;

// audio: [B, L, 84] -> tanh(x W) [B, L, 16]
void save_audio_encoder(const fs::path& path, const torch::Tensor& w) {
  torch::jit::Module m("AudioEnc");
  m.register_parameter("w", w, /*is_buffer=*/false);
  m.define(R"(
def forward(self, x):
    return torch.tanh(torch.matmul(x, self.w))
)");
  m.save(path.string());
}

// text: [N, K] ids -> mean over tokens of an embedding table [N, 8]
void save_text_encoder(const fs::path& path) {
  torch::jit::Module m("TextEnc");
  m.register_parameter("emb", torch::randn({512, 8}), false);
  m.define(R"(
def forward(self, tokens):
    return torch.embedding(self.emb, torch.remainder(tokens, 512)).mean(1)
)");
  m.save(path.string());
}

torch::Tensor stored_script_parameter(const fs::path& checkpoint, const std::string& key, const std::string& name) {
  CheckpointFile f = read_checkpoint_file(checkpoint);
  torch::serialize::InputArchive root;
  std::istringstream in(f.archive);
  root.load_from(in);
  torch::Tensor bytes;
  root.read(key, bytes);
  std::istringstream script(std::string(reinterpret_cast<const char*>(bytes.data_ptr<uint8_t>()),
                                        static_cast<std::size_t>(bytes.numel())));
  return torch::jit::load(script).attr(name).toTensor();
}

FrameFeatures first_test_features(const fs::path& data, std::size_t frames) {
  FrameFeatures f = read_frame_features(data / "clips" / dataset_clips(data, "test").front() / "features.t2sf");
  f.f0_hz.resize(frames);
  f.voicing.resize(frames);
  f.loudness_dbfs.resize(frames);
  f.onset_strength.resize(frames);
  f.log_mel.resize(frames * static_cast<std::size_t>(f.mel_bands));
  return f;
}

// A few steps of batch 2, window 32, on the CPU.
TrainOptions short_run(const fs::path& data, const fs::path& run, int steps) {
  TrainOptions o;
  o.data_dir = data;
  o.output_dir = run;
  o.steps = steps;
  o.batch_size = 2;
  o.window = 32;
  o.checkpoint_every = steps;
  o.log_every = 1;
  o.eval_windows = 2;
  o.seed = 9;
  o.device = "cpu";
  return o;
}

TEST(ScriptEncoders, TrainWithThemAndGenerateFromTheSelfContainedCheckpoint) {
  const fs::path data = test::train_dataset();
  const fs::path dir = test::scratch_dir("encoders"), pt = dir / "pt";
  fs::create_directories(pt);
  torch::manual_seed(4);
  const torch::Tensor w = torch::randn({84, 16}) * 0.1;
  save_audio_encoder(pt / "audio.pt", w);
  save_text_encoder(pt / "text.pt");

  TrainOptions o = short_run(data, dir / "run", 3);
  o.audio_encoder = pt / "audio.pt";
  o.text_encoder = pt / "text.pt";
  TrainResult r = train_generator(o);
  ASSERT_EQ(r.losses.size(), 3u);
  for (double l : r.losses) EXPECT_TRUE(std::isfinite(l));

  const fs::path ckpt = checkpoint_path(o.output_dir);
  const auto header = read_checkpoint_file(ckpt).header;
  EXPECT_EQ(header.at("config").at("audio_encoder_dim"), 16);
  EXPECT_EQ(header.at("config").at("text_encoder_dim"), 8);
  EXPECT_EQ(header.at("train").at("audio_encoder").get<std::string>().rfind("crc32:", 0), 0u);
  // frozen: the stored module's weights are the ones it was saved with
  EXPECT_TRUE(torch::equal(stored_script_parameter(ckpt, "audio_encoder_script", "w"), w));

  // resumes without the flags (the checkpoint has the modules) ...
  fs::remove_all(pt);
  o.audio_encoder.clear();
  o.text_encoder.clear();
  o.resume = true;
  o.steps = 4;
  r = train_generator(o);
  EXPECT_EQ(r.first_step, 3);
  EXPECT_EQ(r.losses.size(), 1u);

  // ... and generates without the .pt files, also from a release copy
  Generator g = Generator::load(ckpt, "cpu");
  EXPECT_EQ(g.config().audio_encoder_dim, 16);
  FrameFeatures f = first_test_features(data, 40);
  auto subs = load_motion_subtitles(data / "clips" / dataset_clips(data, "test").front() / "subtitles.srt");
  MotionSequence m = g.generate(f, subs, {.seed = 1, .guidance = 2.0, .steps = 3});
  ASSERT_EQ(m.frames(), 40u);
  for (float v : m.expression) ASSERT_TRUE(std::isfinite(v));
  g.save_release(dir / "release.t2s");
  MotionSequence again = Generator::load(dir / "release.t2s", "cpu").generate(f, subs, {.seed = 1, .guidance = 2.0, .steps = 3});
  EXPECT_EQ(again.expression, m.expression);
  EXPECT_EQ(again.neck_pose, m.neck_pose);
}

TEST(ScriptEncoders, AWrongFileOrContractIsAnInputError) {
  const fs::path data = test::train_dataset();
  const fs::path dir = test::scratch_dir("encoders-wrong");
  TrainOptions o = short_run(data, dir / "run", 1);
  test::write_file(dir / "not-a-module.pt", "just text");
  o.audio_encoder = dir / "not-a-module.pt";
  try {
    train_generator(o);
    FAIL() << "accepted a text file as a TorchScript module";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a TorchScript module"), std::string::npos) << e.what();
  }
  // a module that does not keep the frame axis
  torch::jit::Module m("Bad");
  m.define(R"(
def forward(self, x):
    return x.mean(1)
)");
  m.save((dir / "bad.pt").string());
  o.audio_encoder = dir / "bad.pt";
  try {
    train_generator(o);
    FAIL() << "accepted an audio encoder with output [B, 84]";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("[B, L, C]"), std::string::npos) << e.what();
  }
  // the CLI: exit 2
  auto r = test::run_think2sing("-q train " + data.string() + " -o " + (dir / "cli").string() +
                                " --train-steps 1 --window 32 --text-encoder " + (dir / "not-a-module.pt").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a TorchScript module"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace t2s
