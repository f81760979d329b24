#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <set>

#include "cli/commands.h"
#include "cli/progress-bar.h"
#include "test-support.h"

namespace t2s {
namespace {

// Every (sub)subcommand path, e.g. {"dataset", "build"}.
void collect_commands(CLI::App* app, std::vector<std::string> path, std::vector<std::vector<std::string>>* out) {
  for (auto* sub : app->get_subcommands({})) {
    auto p = path;
    p.push_back(sub->get_name());
    out->push_back(p);
    collect_commands(sub, p, out);
  }
}

TEST(Cli, NoTwoOptionsShareAFlagOrEnvironmentVariable) {
  auto program = cli::make_program();
  std::map<std::string, std::string> env_to_flag;  // an env var must always mean the same option
  std::function<void(CLI::App*, std::set<std::string>)> walk = [&](CLI::App* app, std::set<std::string> inherited) {
    std::set<std::string> mine;
    for (const auto* opt : app->get_options()) {
      std::vector<std::string> names;
      for (const auto& n : opt->get_lnames()) names.push_back("--" + n);
      for (const auto& n : opt->get_snames()) names.push_back("-" + n);
      for (const auto& n : names) {
        if (n == "--help" || n == "-h") continue;
        EXPECT_FALSE(inherited.count(n)) << app->get_name() << ": " << n << " shadows a parent's option";
        EXPECT_TRUE(mine.insert(n).second) << app->get_name() << ": " << n << " declared twice";
      }
      EXPECT_FALSE(opt->get_description().empty()) << app->get_name() << ": " << opt->get_name() << " has no help text";
      const std::string env = opt->get_envname();
      if (!env.empty()) {
        auto [it, fresh] = env_to_flag.emplace(env, opt->get_name() + "|" + opt->get_description());
        EXPECT_TRUE(fresh || it->second == opt->get_name() + "|" + opt->get_description())
            << env << " is used by two different options: " << it->second << " and " << opt->get_name();
      }
    }
    for (auto& n : mine) inherited.insert(n);
    for (auto* sub : app->get_subcommands({})) walk(sub, inherited);
  };
  walk(program->app.get(), {});
  EXPECT_GE(env_to_flag.size(), 5u);
}

TEST(Cli, EveryCommandListsItsOptionsWithDefaults) {
  auto program = cli::make_program();
  std::vector<std::vector<std::string>> commands;
  collect_commands(program->app.get(), {}, &commands);
  std::set<std::string> top;
  for (const auto& c : commands) top.insert(c[0]);
  for (const char* name : {"analyze", "annotate", "synth", "dataset", "index", "subtitles", "train", "animate", "render",
                           "export", "eval", "serve", "bench"}) {
    EXPECT_TRUE(top.count(name)) << name;
  }
  auto root = test::run_think2sing("--help");
  EXPECT_EQ(root.exit_code, 0);
  EXPECT_NE(root.output.find("animate"), std::string::npos);
  for (const auto& c : commands) {
    std::string args;
    for (const auto& part : c) args += part + " ";
    auto r = test::run_think2sing(args + "--help");
    EXPECT_EQ(r.exit_code, 0) << args << r.output;
    EXPECT_NE(r.output.find("Options:"), std::string::npos) << args;
  }
  // Defaults are shown next to their options.
  EXPECT_NE(test::run_think2sing("animate --help").output.find("--guidance FLOAT:FLOAT in [0 - 20]=1.5"), std::string::npos);
  EXPECT_NE(test::run_think2sing("serve --help").output.find("=8417"), std::string::npos);
  EXPECT_NE(test::run_think2sing("animate --help").output.find("(Env:THINK2SING_MODEL)"), std::string::npos);
}

TEST(Cli, UserErrorsPrintOneErrorLineAndExit2) {
  auto dir = test::scratch_dir("cli-errors");
  auto one_error_line = [](const test::RunResult& r) {
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(r.signal, 0);
    EXPECT_EQ(r.output.rfind("error: ", 0), 0u) << r.output;
  };
  // serving beyond loopback without a token is refused before anything is written
  auto r = test::run_think2sing("serve --host 0.0.0.0 --workspace " + (dir / "ws").string());
  one_error_line(r);
  EXPECT_NE(r.output.find("--token"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "ws"));
  one_error_line(test::run_think2sing("no-such-command"));
  one_error_line(test::run_think2sing("serve --port 99999"));
  one_error_line(test::run_think2sing("animate " + (dir / "missing.wav").string() + " -o out"));
  test::write_file(dir / "garbage.npz", "this is not a zip file at all, but it is long enough");
  r = test::run_think2sing("export " + (dir / "garbage.npz").string() + " --format npz -o " + (dir / "x.npz").string());
  one_error_line(r);
  EXPECT_NE(r.output.find("garbage.npz"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.npz"));
}

TEST(Cli, ExportNpzNormalisesANumpyFileAtomically) {
  auto dir = test::scratch_dir("cli-export");
  auto src = dir / "np.npz";
  auto py = test::run_command(std::string(test::kPython) + " " + T2S_SOURCE_DIR + "/tests/python/npz_interop.py write " + src.string());
  ASSERT_EQ(py.exit_code, 0) << py.output;
  auto r = test::run_think2sing("-q export " + src.string() + " --format npz -o " + (dir / "out.npz").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");  // --quiet
  auto check = test::run_command(std::string(test::kPython) + " -c \"import numpy as np; m = np.load('" + (dir / "out.npz").string() +
                                 "'); assert m['expression'].dtype == np.float32 and m['global_pose'].shape == (7, 3); print('ok')\"");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  // Into a directory that does not exist: a clear error and nothing written.
  r = test::run_think2sing("export " + src.string() + " --format npz -o " + (dir / "nope" / "out.npz").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  std::size_t files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);  // np.npz and out.npz: no temp files left behind
}

TEST(Cli, BinaryResolvesBlasToOpenBlas) {
  auto r = test::run_command("ldd " + std::string(T2S_BINARY));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("libblas.so.3"), std::string::npos) << r.output;
  auto check = test::run_command(std::string("bash ") + T2S_SOURCE_DIR + "/scripts/setup.sh --check-blas " + T2S_BINARY);
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("openblas"), std::string::npos) << check.output;
}

TEST(Cli, ProgressBarLineHasPercentRateAndEta) {
  auto line = cli::ProgressBar::format("analyze", 30, 120, 3.0, "frames", "pitch");
  EXPECT_NE(line.find(" 25%"), std::string::npos) << line;
  EXPECT_NE(line.find("30/120"), std::string::npos) << line;
  EXPECT_NE(line.find("10.0 frames/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 00:09"), std::string::npos) << line;
  EXPECT_NE(line.find("pitch"), std::string::npos) << line;
  auto unknown = cli::ProgressBar::format("scan", 7, 0, 2.0, "files", "");
  EXPECT_NE(unknown.find("elapsed 00:02"), std::string::npos) << unknown;
}

}  // namespace
}  // namespace t2s
