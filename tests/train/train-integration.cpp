// Issue 7 acceptance (integration): `think2sing train` end to end on a 12-song synthetic dataset,
// kill -9 mid-run + --resume reproducing the uninterrupted loss sequence exactly, refusal of
// corrupt or mismatching checkpoints, and generation through the Generator API.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "test-support.h"
#include "think2sing/audio/frame-features.h"
#include "think2sing/core/error.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/model/checkpoint-file.h"
#include "think2sing/model/generator.h"
#include "think2sing/train/trainer.h"
#include "train-corpus.h"

extern char** environ;

namespace t2s {
namespace {

namespace fs = std::filesystem;

const std::string kArgs = " --train-steps 200 --batch-size 4 --window 32 --checkpoint-every 20 --log-every 4 "
                          "--eval-windows 8 --seed 3";

class Train : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    try {
      data = test::train_dataset();
    } catch (const std::exception& e) {
      setup_error = e.what();
      return;
    }
    // One uninterrupted reference run, shared by the ctest processes; the folder name carries the
    // arguments so that a change of kArgs makes a new run.
    const auto root = test::shared_test_data(
        "train-integration-" + std::to_string(std::hash<std::string>{}(kArgs)),
        {"--threads 1 train " + data.string() + " -o {root}/uninterrupted" + kArgs}, &setup_error);
    run = root / "uninterrupted";
  }
  void SetUp() override { ASSERT_TRUE(setup_error.empty()) << setup_error; }
  static fs::path data, run;
  static std::string setup_error;
};
fs::path Train::data, Train::run;
std::string Train::setup_error;

TEST_F(Train, WritesACheckpointMetricsAndALossPlot) {
  EXPECT_TRUE(fs::exists(checkpoint_path(run)));
  EXPECT_TRUE(fs::exists(run / "loss.svg"));
  auto losses = test::step_losses(run / "metrics.jsonl");
  ASSERT_EQ(losses.size(), 200u);
  EXPECT_EQ(losses.begin()->first, 1);
  for (auto [step, loss] : losses) EXPECT_TRUE(std::isfinite(loss)) << step;
  EXPECT_NE(test::read_file(run / "loss.svg").find("<svg"), std::string::npos);
  // adaptive weights are logged every --log-every steps
  std::ifstream in(run / "metrics.jsonl");
  std::string line;
  int weighted = 0;
  while (std::getline(in, line)) weighted += nlohmann::json::parse(line).contains("weights");
  EXPECT_EQ(weighted, 200 / 4);
}

TEST_F(Train, KillNineAndResumeGiveTheUninterruptedLossSequence) {
  const fs::path dir = test::scratch_dir("train-resume");
  const std::string cmd = std::string(T2S_BINARY) + " --threads 1 -q train " + data.string() + " -o " + dir.string() + kArgs;
  pid_t pid = 0;
  const char* argv[] = {"/bin/sh", "-c", nullptr, nullptr};
  const std::string exec_cmd = "exec " + cmd + " >" + (dir.parent_path() / "train-resume.log").string() + " 2>&1";
  argv[2] = exec_cmd.c_str();
  ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ), 0);
  // wait for the second checkpoint (step 40), then kill -9 between checkpoints
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  int status = 0;
  bool exited = false;
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    auto losses = test::step_losses(dir / "metrics.jsonl");
    if (!losses.empty() && losses.rbegin()->first >= 40) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(exited) << "the run ended before it could be killed: " << test::read_file(dir.parent_path() / "train-resume.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  ::kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  auto before = test::step_losses(dir / "metrics.jsonl");
  ASSERT_LT(before.rbegin()->first, 200) << "killed too late";
  auto r = test::run_think2sing("--threads 1 -q train " + data.string() + " -o " + dir.string() + kArgs + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto resumed = test::step_losses(dir / "metrics.jsonl");
  auto reference = test::step_losses(run / "metrics.jsonl");
  ASSERT_EQ(resumed.size(), reference.size());
  for (auto [step, loss] : reference) EXPECT_EQ(resumed[step], loss) << "step " << step;
}

TEST_F(Train, CorruptOrMismatchingCheckpointsAreRefused) {
  const fs::path dir = test::scratch_dir("train-corrupt");
  fs::copy_file(checkpoint_path(run), checkpoint_path(dir));
  std::string bytes = test::read_file(checkpoint_path(dir));
  bytes[bytes.size() / 2] ^= 0x10;
  test::write_file(checkpoint_path(dir), bytes);
  auto r = test::run_think2sing("-q train " + data.string() + " -o " + dir.string() + kArgs + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("checksum"), std::string::npos) << r.output;
  EXPECT_THROW(Generator::load(checkpoint_path(dir)), InputError);

  fs::copy_file(checkpoint_path(run), checkpoint_path(dir), fs::copy_options::overwrite_existing);
  r = test::run_think2sing("-q train " + data.string() + " -o " + dir.string() +
                           " --train-steps 300 --batch-size 5 --window 32 --seed 3 --resume");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("batch_size"), std::string::npos) << r.output;

  test::write_file(checkpoint_path(dir), "not a checkpoint at all, just text");
  r = test::run_think2sing("-q train " + data.string() + " -o " + dir.string() + kArgs + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a think2sing checkpoint"), std::string::npos) << r.output;
}

// A checkpoint from before norm.neck_p99: --resume with nothing left to train adds it (the same split's)
// and saves it at the step it was.
TEST_F(Train, ResumingAnOlderCheckpointAddsTheNecksP99) {
  const fs::path dir = test::scratch_dir("train-neck-p99");
  CheckpointFile f = read_checkpoint_file(checkpoint_path(run));
  const auto p99 = f.header.at("norm").at("neck_p99").get<std::vector<float>>();
  ASSERT_EQ(p99.size(), 3u);
  for (float v : p99) EXPECT_GT(v, 1e-3f);  // the corpus's heads move
  f.header["norm"].erase("neck_p99");
  write_checkpoint_file(checkpoint_path(dir), f);
  fs::copy_file(run / "metrics.jsonl", dir / "metrics.jsonl");
  auto r = test::run_think2sing("--threads 1 -q train " + data.string() + " -o " + dir.string() + kArgs + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CheckpointFile g = read_checkpoint_file(checkpoint_path(dir));
  EXPECT_EQ(g.header.at("norm").at("neck_p99").get<std::vector<float>>(), p99);
  EXPECT_EQ(g.header.at("step"), f.header.at("step"));
  EXPECT_EQ(Generator::load(checkpoint_path(dir)).trained_steps(), f.header.at("step").get<int>());
}

// --lr-schedule cosine: the rate falls from --lr to --lr-final x --lr over the run, the first update
// is the constant run's, the later ones are not; a constant run's checkpoint is not resumed as cosine.
TEST_F(Train, ACosineScheduleLowersTheRateAndIsKeptByTheCheckpoint) {
  const fs::path dir = test::scratch_dir("train-cosine");
  auto r = test::run_think2sing("--threads 1 -q train " + data.string() + " -o " + dir.string() +
                                " --train-steps 20 --batch-size 4 --window 32 --checkpoint-every 20 --log-every 4"
                                " --eval-windows 8 --seed 3 --lr-schedule cosine --lr-final 0.1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "metrics.jsonl");
  std::vector<double> rates;
  std::string line;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line);
    if (j.contains("lr")) rates.push_back(j.at("lr").get<double>());
  }
  ASSERT_EQ(rates.size(), 20u);
  EXPECT_DOUBLE_EQ(rates.front(), 4e-4);
  for (std::size_t i = 1; i < rates.size(); ++i) EXPECT_LT(rates[i], rates[i - 1]) << i;
  // the last update is step 19 of 20, one step short of the end: 4e-5 + 3.6e-4 (1 + cos 0.95 pi) / 2
  EXPECT_NEAR(rates.back(), 4e-5 + 3.6e-4 * 0.5 * (1.0 + std::cos(std::acos(-1.0) * 19.0 / 20.0)), 1e-12);
  auto losses = test::step_losses(dir / "metrics.jsonl");
  auto reference = test::step_losses(run / "metrics.jsonl");
  EXPECT_EQ(losses[2], reference[2]);  // after one update at the full rate
  EXPECT_NE(losses[20], reference[20]);

  const fs::path constant = test::scratch_dir("train-cosine-refused");
  fs::copy_file(checkpoint_path(run), checkpoint_path(constant));
  r = test::run_think2sing("-q train " + data.string() + " -o " + constant.string() + kArgs + " --lr-schedule cosine --resume");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("lr_schedule"), std::string::npos) << r.output;
  r = test::run_think2sing("-q train " + data.string() + " -o " + dir.string() +
                           " --train-steps 30 --batch-size 4 --window 32 --seed 3 --lr-schedule cosine --lr-final 0.2 --resume");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("lr_final"), std::string::npos) << r.output;
}

// --init-from: a new run from the reference run's weights (its held-out loss before any update is the
// reference's last one; it counts its own steps); --own-intensity-share, --jaw-weight and --lip-weight
// change the loss, are kept by the checkpoint and refused on resume when they differ; the mismatches are user errors.
TEST_F(Train, InitFromStartsANewRunFromAModelsWeightsAndTheOwnShareWeighsTheLoss) {
  const std::string ckpt = checkpoint_path(run).string();
  const std::string args = " --train-steps 4 --batch-size 4 --window 32 --checkpoint-every 4 --log-every 4 --eval-windows 8 --seed 3";
  const fs::path half = test::scratch_dir("train-init-half");
  auto r = test::run_think2sing("--threads 1 -q train " + data.string() + " -o " + half.string() + args + " --init-from " + ckpt);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto reference = test::metric_by_step(run / "metrics.jsonl", "heldout_x0");
  const auto started = test::metric_by_step(half / "metrics.jsonl", "heldout_x0");
  ASSERT_TRUE(started.count(0));
  EXPECT_NEAR(started.at(0), reference.rbegin()->second, 1e-6 * reference.rbegin()->second);
  EXPECT_LT(started.at(0), reference.begin()->second);  // not a fresh model's
  EXPECT_EQ(Generator::load(checkpoint_path(half)).trained_steps(), 4);

  // A fine-tune with `flag`: its first loss (against `half`'s, by the caller), and its checkpoint refused
  // by a resume without the flag, naming `key`.
  const double first = test::step_losses(half / "metrics.jsonl").at(1);
  auto fine_tune = [&](const std::string& name, const std::string& flag, const std::string& key) {
    const fs::path dir = test::scratch_dir("train-init-" + name);
    auto run_r = test::run_think2sing("--threads 1 -q train " + data.string() + " -o " + dir.string() + args +
                                      " --init-from " + ckpt + " " + flag);
    EXPECT_EQ(run_r.exit_code, 0) << run_r.output;
    auto resume_r = test::run_think2sing("-q train " + data.string() + " -o " + dir.string() +
                                         " --train-steps 8 --batch-size 4 --window 32 --seed 3 --resume");
    EXPECT_EQ(resume_r.exit_code, 2) << resume_r.output;
    EXPECT_NE(resume_r.output.find(key), std::string::npos) << resume_r.output;
    return test::step_losses(dir / "metrics.jsonl").at(1);
  };
  EXPECT_NE(fine_tune("most", "--own-intensity-share 0.9", "own_intensity_share"), first);
  EXPECT_NE(fine_tune("jaw", "--jaw-weight 10", "jaw_weight"), first);
  EXPECT_GT(fine_tune("lip", "--lip-weight 1", "lip_weight"), first);

  r = test::run_think2sing("-q train " + data.string() + " -o " + half.string() + args + " --init-from " + ckpt + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = test::run_think2sing("-q train " + data.string() + " -o " + test::scratch_dir("train-init-variant").string() + args +
                           " --init-from " + ckpt + " --variant direct-flame");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not small direct-flame"), std::string::npos) << r.output;
}

TEST_F(Train, TheGeneratorLoadsTheCheckpointAndMakesMotion) {
  Generator g = Generator::load(checkpoint_path(run));
  EXPECT_EQ(g.trained_steps(), 200);
  EXPECT_EQ(g.window(), 32);
  EXPECT_EQ(g.head_model(), "t2s-head-v1");
  const std::string clip = dataset_clips(data, "test").front();
  FrameFeatures f = read_frame_features(data / "clips" / clip / "features.t2sf");
  auto subs = load_motion_subtitles(data / "clips" / clip / "subtitles.srt");
  f.f0_hz.resize(100);  // 100 frames: windows 0..32..64 and one shifted back to 68
  f.voicing.resize(100);
  f.loudness_dbfs.resize(100);
  f.onset_strength.resize(100);
  f.log_mel.resize(100 * static_cast<std::size_t>(f.mel_bands));
  MotionSequence m = g.generate(f, subs, {.seed = 1, .guidance = 2.0, .steps = 5});
  ASSERT_EQ(m.frames(), 100u);
  EXPECT_EQ(m.num_expressions, static_cast<std::size_t>(g.config().num_expressions));
  EXPECT_EQ(m.expression.size(), 100u * m.num_expressions);
  for (float v : m.expression) ASSERT_TRUE(std::isfinite(v));
  for (float v : m.neck_pose) ASSERT_TRUE(std::isfinite(v));
  // deterministic for a seed, different for another
  MotionSequence again = g.generate(f, subs, {.seed = 1, .guidance = 2.0, .steps = 5});
  EXPECT_EQ(again.expression, m.expression);
  MotionSequence other = g.generate(f, subs, {.seed = 2, .guidance = 2.0, .steps = 5});
  EXPECT_NE(other.expression, m.expression);
}

}  // namespace
}  // namespace t2s
