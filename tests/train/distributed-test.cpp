// Distributed data-parallel plumbing (issue 7): torchrun's environment contract, the worker command
// line of --nproc, and the local launcher (success, a failing worker, a worker killed by a signal).
#include <gtest/gtest.h>

#include <map>

#include "test-support.h"
#include "think2sing/core/error.h"
#include "think2sing/train/distributed.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;

DistributedEnv parse(const std::map<std::string, std::string>& vars) {
  return parse_distributed_env([&](const char* name) -> const char* {
    auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  });
}

std::string error_of(const std::map<std::string, std::string>& vars) {
  try {
    parse(vars);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(DistributedEnv, UnsetOrOneWorkerIsASingleProcess) {
  EXPECT_FALSE(parse({}).distributed());
  EXPECT_EQ(parse({}).world_size, 1);
  auto one = parse({{"WORLD_SIZE", "1"}, {"RANK", "0"}, {"LOCAL_RANK", "0"}, {"MASTER_ADDR", "x"}, {"MASTER_PORT", "1"}});
  EXPECT_FALSE(one.distributed());
  EXPECT_EQ(one.rank, 0);
}

TEST(DistributedEnv, ReadsTorchrunsVariables) {
  auto env = parse({{"WORLD_SIZE", "4"}, {"RANK", "3"}, {"LOCAL_RANK", "1"}, {"MASTER_ADDR", "node0"}, {"MASTER_PORT", "29500"}});
  EXPECT_TRUE(env.distributed());
  EXPECT_EQ(env.world_size, 4);
  EXPECT_EQ(env.rank, 3);
  EXPECT_EQ(env.local_rank, 1);
  EXPECT_EQ(env.master_addr, "node0");
  EXPECT_EQ(env.master_port, 29500);
}

TEST(DistributedEnv, MalformedOrMissingValuesNameTheVariable) {
  const std::map<std::string, std::string> ok = {
      {"WORLD_SIZE", "2"}, {"RANK", "1"}, {"LOCAL_RANK", "1"}, {"MASTER_ADDR", "127.0.0.1"}, {"MASTER_PORT", "1234"}};
  for (const char* name : {"RANK", "LOCAL_RANK", "MASTER_ADDR", "MASTER_PORT"}) {
    auto vars = ok;
    vars.erase(name);
    EXPECT_NE(error_of(vars).find(std::string(name) + " is not set"), std::string::npos) << name << ": " << error_of(vars);
  }
  auto bad = [&](const char* name, const char* value) {
    auto vars = ok;
    vars[name] = value;
    return error_of(vars);
  };
  EXPECT_NE(bad("WORLD_SIZE", "two").find("WORLD_SIZE='two'"), std::string::npos);
  EXPECT_NE(bad("WORLD_SIZE", "0").find("WORLD_SIZE"), std::string::npos);
  EXPECT_NE(bad("RANK", "2").find("RANK='2'"), std::string::npos);  // rank >= world size
  EXPECT_NE(bad("RANK", "-1").find("RANK"), std::string::npos);
  EXPECT_NE(bad("MASTER_PORT", "70000").find("MASTER_PORT"), std::string::npos);
  EXPECT_NE(bad("MASTER_PORT", "12x").find("MASTER_PORT"), std::string::npos);
  EXPECT_NE(bad("MASTER_ADDR", "").find("MASTER_ADDR is not set"), std::string::npos);
  // partial: a rank without a world size
  EXPECT_NE(error_of({{"RANK", "1"}}).find("RANK=1 but WORLD_SIZE is not set"), std::string::npos);
}

TEST(LocalLaunch, WorkerArgumentsDropNprocAndShareTheThreads) {
  EXPECT_EQ(worker_arguments({"--threads", "8", "-q", "train", "data", "--nproc", "4", "-o", "run"}, 2),
            (std::vector<std::string>{"--threads", "2", "-q", "train", "data", "-o", "run"}));
  EXPECT_EQ(worker_arguments({"train", "--nproc=2", "--threads=3", "d"}, 1),
            (std::vector<std::string>{"--threads", "1", "train", "d"}));
}

TEST(LocalLaunch, EveryWorkerGetsItsRankAndTheRendezvous) {
  const fs::path dir = test::scratch_dir("launch-ok");
  LocalLaunch l;
  l.executable = "/bin/sh";
  l.arguments = {"-c", "test \"$MASTER_ADDR\" = 127.0.0.1 && test -n \"$MASTER_PORT\" && echo \"$WORLD_SIZE $LOCAL_RANK\" > " +
                           dir.string() + "/rank$RANK"};
  l.workers = 3;
  int failed = 7;
  EXPECT_EQ(launch_local_workers(l, &failed), 0);
  EXPECT_EQ(failed, -1);
  for (int r = 0; r < 3; ++r)
    EXPECT_EQ(test::read_file(dir / ("rank" + std::to_string(r))), "3 " + std::to_string(r) + "\n") << r;
}

TEST(LocalLaunch, AFailingWorkerStopsTheOthersAndGivesItsStatus) {
  LocalLaunch l;
  l.executable = "/bin/sh";
  // rank 1 fails at once; the others would wait ten minutes (as workers blocked in a collective)
  l.arguments = {"-c", "if [ \"$RANK\" = 1 ]; then exit 3; fi; exec sleep 600"};
  l.workers = 3;
  int failed = -1;
  EXPECT_EQ(launch_local_workers(l, &failed), 3);
  EXPECT_EQ(failed, 1);
}

TEST(LocalLaunch, AWorkerKilledByASignalIsAFailure) {
  LocalLaunch l;
  l.executable = "/bin/sh";
  l.arguments = {"-c", "if [ \"$RANK\" = 0 ]; then kill -9 $$; fi; exec sleep 600"};
  l.workers = 2;
  int failed = -1;
  EXPECT_EQ(launch_local_workers(l, &failed), 128 + 9);
  EXPECT_EQ(failed, 0);
}

TEST(LocalLaunch, FreePortIsAUsablePort) {
  const int p = free_local_port();
  EXPECT_GT(p, 0);
  EXPECT_LT(p, 65536);
}

}  // namespace
}  // namespace t2s
