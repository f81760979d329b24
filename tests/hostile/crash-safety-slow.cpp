// Issue 11, crash safety: kill -9 at random (seeded) points of `animate`, `dataset build` and
// `train`. After every kill each output is complete (reads back whole) or absent; what a kill may
// leave besides is a hidden temporary (`.NAME.tmp-PID-N` of core/atomic-file.h, or a clip's
// `.NAME.tmp/` folder), never under an output's name, and the next run removes it. `dataset build`
// rerun resumes (finished clips are skipped), and `train --resume` continues from the last
// checkpoint to the end. Also: --resume refuses truncated and wrong-version checkpoints with exit 2.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <random>
#include <thread>

#include "hostile-run.h"
#include "output-check.h"
#include "test-support.h"
#include "think2sing/dataset/dataset-index.h"
#include "think2sing/train/trainer.h"

extern char** environ;

namespace t2s {
namespace {

namespace fs = std::filesystem;

constexpr int kKills = 5;

// Starts `think2sing ARGS` with output to `log`; returns its pid.
pid_t spawn(const std::string& args, const fs::path& log) {
  const std::string cmd = "exec " + std::string(T2S_BINARY) + " " + args + " >" + log.string() + " 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) return -1;
  return pid;
}

// Runs to the end; returns the wall time in seconds (-1 on failure).
double timed_run(const std::string& args, const fs::path& log) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = spawn(args, log);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Starts the run and SIGKILLs it after `delay_s` (or when `ready()` first holds, then `delay_s`
// more). Returns true when it was killed, false when it had already finished.
bool run_and_kill(const std::string& args, const fs::path& log, double delay_s, const std::function<bool()>& ready = {}) {
  const pid_t pid = spawn(args, log);
  int status = 0;
  auto t0 = std::chrono::steady_clock::now();
  bool armed = !ready;
  for (;;) {
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    if (!armed && ready()) {
      armed = true;
      t0 = std::chrono::steady_clock::now();
    }
    if (armed && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= delay_s) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status);
}

// Every file under `dir` is a complete output or a hidden temporary; returns the temporaries.
std::vector<std::string> check_outputs(const fs::path& dir, const std::string& when) {
  std::vector<std::string> temps;
  for (const auto& f : test::files_under(dir)) {
    bool temp = test::is_temp_name(f);
    for (fs::path p = fs::path(f).parent_path(); !p.empty(); p = p.parent_path())
      if (p.filename().string().front() == '.' && p.filename().string().find(".tmp") != std::string::npos) temp = true;
    if (temp) {
      temps.push_back(f);
      continue;
    }
    EXPECT_EQ(test::incomplete_output(dir / f), "") << when << ": " << f;
  }
  return temps;
}

std::string song_args() {
  const fs::path demo = fs::path(T2S_SOURCE_DIR) / "data" / "demo";
  return (demo / "daisy.flac").string() + " --lyrics " + (demo / "daisy.txt").string();
}

TEST(CrashSafety, AnimateKilledAtRandomPointsLeavesCompleteOrAbsentOutputs) {
  const fs::path dir = test::scratch_dir("crash-animate");
  const std::string common = "--threads 1 -q animate " + song_args() + " --no-video -o ";
  // The shorter of two uninterrupted runs: under ctest -j2 one run can take much longer than the next,
  // and a kill delay past a faster run's end kills nothing.
  const double first = timed_run(common + (dir / "reference").string(), dir / "reference.log");
  ASSERT_GT(first, 0.0) << test::read_file(dir / "reference.log");
  const double second = timed_run(common + (dir / "reference-again").string(), dir / "reference.log");
  ASSERT_GT(second, 0.0) << test::read_file(dir / "reference.log");
  const double full = std::min(first, second);
  const auto reference = test::files_under(dir / "reference");
  std::mt19937 rng(11);
  // a run may be faster still: under ctest -j2 a killed run finished in under 0.8 of the shorter reference
  std::uniform_real_distribution<double> when(0.05 * full, 0.6 * full);
  int killed = 0, temps_seen = 0;
  for (int k = 0; k < kKills; ++k) {
    const fs::path out = dir / ("run" + std::to_string(k));
    const double delay = when(rng);
    killed += run_and_kill(common + out.string(), dir / "killed.log", delay);
    const auto temps = check_outputs(out, "killed at " + std::to_string(delay) + " s");
    temps_seen += static_cast<int>(temps.size());
    // What a kill during a write leaves, for sure: a temporary of a process that is gone. One of a
    // live process (this test) must survive the rerun.
    fs::create_directories(out);
    const pid_t dead = spawn("--version", dir / "version.log");
    waitpid(dead, nullptr, 0);
    const fs::path stale = out / (".analysis.json.tmp-" + std::to_string(dead) + "-3");
    const fs::path live = out / (".motion.npz.tmp-" + std::to_string(::getpid()) + "-0");
    test::write_file(stale, "{\"half\": ");
    test::write_file(live, "PK");
    // The rerun into the same folder completes it and removes the killed run's temporaries.
    auto r = test::run_hostile(test::split_args(common + out.string()), dir / "rerun-log");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_TRUE(fs::exists(live));
    fs::remove(live);
    EXPECT_EQ(check_outputs(out, "after the rerun"), std::vector<std::string>{});
    EXPECT_EQ(test::files_under(out), reference);
  }
  std::cout << "[crash-safety] animate: " << full << " s uninterrupted, " << killed << "/" << kKills << " runs killed, "
            << temps_seen << " hidden temporaries left by kills (removed by the reruns)\n";
  EXPECT_GE(killed, kKills - 1) << "the delays should fall inside the run";
}

TEST(CrashSafety, DatasetBuildKilledThenRerunResumes) {
  std::string error;
  const fs::path corpus = test::shared_test_data("crash-corpus", {"synth --songs 6 --seed 11 --lines-per-song 6-9 --lyric-overlap -o {root}/corpus"}, &error) / "corpus";
  ASSERT_TRUE(error.empty()) << error;
  const fs::path dir = test::scratch_dir("crash-dataset");
  const std::string common = "--threads 1 -q dataset build " + corpus.string() + " -o ";
  const double full = timed_run(common + (dir / "reference").string(), dir / "reference.log");
  ASSERT_GT(full, 0.0) << test::read_file(dir / "reference.log");
  const auto reference_train = dataset_clips(dir / "reference", "train");
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> when(0.05 * full, full);
  const fs::path out = dir / "data";
  auto finished_clips = [&] {
    int n = 0;
    std::error_code ec;
    for (fs::directory_iterator it(out / "clips", ec), end; !ec && it != end; it.increment(ec))
      n += it->path().filename().string()[0] != '.' && fs::exists(it->path() / "record.json");
    return n;
  };
  int killed = 0;
  for (int k = 0; k < kKills; ++k) {
    // Each kill continues the same folder: the build resumes where the last one stopped. The first
    // is killed a random moment after its first clip is finished, the others at random moments.
    const double delay = k == 0 ? when(rng) / 4 : when(rng) / 2;
    killed += run_and_kill(common + out.string(), dir / "killed.log", delay,
                           k == 0 ? std::function<bool()>([&] { return finished_clips() > 0; }) : std::function<bool()>());
    check_outputs(out, "dataset build killed at " + std::to_string(delay) + " s");
  }
  const int finished = finished_clips();
  EXPECT_GE(finished, 1);
  auto r = test::run_hostile(test::split_args("--threads 1 dataset build " + corpus.string() + " -o " + out.string()), dir / "rerun-log");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(std::to_string(finished) + " already done"), std::string::npos) << r.err;
  EXPECT_EQ(check_outputs(out, "after the rerun"), std::vector<std::string>{});
  EXPECT_EQ(dataset_clips(out, "train"), reference_train);
  std::cout << "[crash-safety] dataset build: " << full << " s uninterrupted, " << killed << " kills, " << finished
            << " clips finished before the rerun resumed\n";
}

TEST(CrashSafety, TrainKilledAfterACheckpointResumesAndRefusesBadCheckpoints) {
  std::string error;
  const fs::path root = test::shared_test_data(
      "crash-train-data", {"synth --songs 3 --seed 11 --lines-per-song 6-9 --lyric-overlap -o {root}/corpus", "dataset build {root}/corpus -o {root}/data"}, &error);
  ASSERT_TRUE(error.empty()) << error;
  const fs::path data = root / "data";
  const fs::path dir = test::scratch_dir("crash-train");
  const std::string args = " --train-steps 60 --batch-size 2 --window 16 --checkpoint-every 10 --log-every 5 --eval-windows 2 --seed 3";
  const std::string common = "--threads 1 -q train " + data.string() + args + " -o ";
  const fs::path run = dir / "run";
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> after(0.0, 1.0);
  int killed = 0;
  for (int k = 0; k < 3; ++k) {
    // Killed at a random moment after a checkpoint exists, then resumed (the first run starts fresh).
    const std::string resume = fs::exists(checkpoint_path(run)) ? " --resume" : "";
    killed += run_and_kill(common + run.string() + resume, dir / "killed.log", after(rng),
                           [&] { return fs::exists(checkpoint_path(run)); });
    ASSERT_TRUE(fs::exists(checkpoint_path(run)));
    check_outputs(run, "train killed");
  }
  auto r = test::run_hostile(test::split_args(common + run.string() + " --resume"), dir / "resume-log");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(check_outputs(run, "after --resume"), std::vector<std::string>{});
  const CheckpointFile last = read_checkpoint_file(checkpoint_path(run));
  EXPECT_EQ(last.header.at("step").get<int>(), 60);
  std::cout << "[crash-safety] train: " << killed << " kills after a checkpoint, --resume finished at step 60\n";

  // Hostile checkpoints for --resume: exit 2, one error line, the run folder's checkpoint untouched.
  const std::string good = test::read_file(checkpoint_path(run));
  struct Bad {
    std::string name, bytes, error;
  };
  std::string wrong_version = good;
  wrong_version[8] = 9;
  const std::vector<Bad> bad = {{"truncated", good.substr(0, good.size() / 3), "truncated"},
                                {"empty", "", "not a think2sing checkpoint"},
                                {"wrong-version", wrong_version, "format version 9"},
                                {"flipped-byte", [&] { std::string b = good; b[b.size() - 100] ^= 1; return b; }(), "checksum"}};
  for (const auto& b : bad) {
    const fs::path bad_run = dir / ("bad-" + b.name);
    fs::create_directories(bad_run);
    test::write_file(checkpoint_path(bad_run), b.bytes);
    auto res = test::run_hostile(test::split_args(common + bad_run.string() + " --resume"), dir / ("log-" + b.name));
    EXPECT_EQ(res.signal, 0) << b.name;
    ASSERT_EQ(res.exit_code, 2) << b.name << ": " << res.err;
    const auto errors = test::error_lines(res.err);
    ASSERT_EQ(errors.size(), 1u) << res.err;
    EXPECT_NE(errors[0].find(b.error), std::string::npos) << errors[0];
    EXPECT_EQ(test::read_file(checkpoint_path(bad_run)), b.bytes) << b.name;
  }
}

}  // namespace
}  // namespace t2s
