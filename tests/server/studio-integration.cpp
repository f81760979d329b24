// The studio as a person uses it: the real `think2sing serve` on a free port with a scratch
// workspace, driven by tests/server/js/studio-e2e.mjs in headless Chromium (a failing job shows
// its error; upload, run, play; an invalid edit shows the validator's message; retime, add and
// delete blocks; edit a mouth block to `smile strongly`, regenerate, mouthSmile rose inside it).
// Screenshots of each step stay in
// T2S_TEST_WORK/server-studio@Studio.UploadPlayEditRegenerateInTheBrowser/shots. Needs node, the
// npm packages of tests/export/js and web (scripts/setup.sh) and Debian's chromium; fails (does
// not skip) with the command to run when one is missing.
#include <gtest/gtest.h>

#include "../export/avatar-fixtures.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <regex>
#include <thread>

#include "test-support.h"

namespace t2s {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const fs::path kSource = T2S_SOURCE_DIR;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// `think2sing serve` in the background; its stderr goes to a log file.
class ServeProcess {
 public:
  ServeProcess(const fs::path& workspace, const fs::path& log) : log_(log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::execl(T2S_BINARY, T2S_BINARY, "serve", "--port", "0", "--workspace", workspace.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~ServeProcess() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  // The URL the server printed, waiting up to `timeout`; empty when it did not start.
  std::string url(std::chrono::seconds timeout) const {
    const std::regex line(R"(think2sing studio: (http://127\.0\.0\.1:[0-9]+/))");
    for (auto until = std::chrono::steady_clock::now() + timeout; std::chrono::steady_clock::now() < until;) {
      std::smatch m;
      const std::string text = fs::exists(log_) ? test::read_file(log_) : "";
      if (std::regex_search(text, m, line)) return m[1];
      if (int status = 0; ::waitpid(pid_, &status, WNOHANG) == pid_) return {};
      std::this_thread::sleep_for(50ms);
    }
    return {};
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
};

TEST(Studio, UploadPlayEditRegenerateInTheBrowser) {
  ASSERT_TRUE(fs::exists(kSource / "tests" / "export" / "js" / "node_modules" / "playwright-core"))
      << "run `npm ci --prefix tests/export/js` (scripts/setup.sh)";
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "run `apt-get install -y chromium` (scripts/setup.sh)";
  ASSERT_TRUE(fs::exists(fs::path(T2S_BINARY).parent_path().parent_path() / "web" / "index.html"))
      << "the studio page is not built: run `npm ci --prefix web` (scripts/setup.sh), then build again";
  const fs::path work = test::scratch_dir("server-studio");
  ServeProcess serve(work / "workspace", work / "serve.log");
  const std::string url = serve.url(120s);
  ASSERT_FALSE(url.empty()) << test::read_file(work / "serve.log");
  // The user's avatar: the ICT scan packed as a creator's glb (tests/export/avatar-fixtures.h).
  std::vector<std::string> channels;
  for (std::string_view c : arkit_channel_names()) if (c != "tongueOut") channels.emplace_back(c);
  test::write_file(work / "avatar.glb", test::make_avatar(test::AvatarKind::kGlb, channels));
  const auto r = test::run_command("node " + q(kSource / "tests" / "server" / "js" / "studio-e2e.mjs") + " " + url + " " +
                                   q(kSource / "data" / "demo" / "daisy.flac") + " " + q(kSource / "data" / "demo" / "daisy.txt") +
                                   " " + q(work / "shots") + " " + q(work / "avatar.glb"));
  EXPECT_EQ(r.exit_code, 0) << r.output << "\n--- serve.log ---\n" << test::read_file(work / "serve.log");
  ASSERT_TRUE(fs::exists(work / "shots" / "result.json")) << r.output;
  const auto result = nlohmann::json::parse(test::read_file(work / "shots" / "result.json"));
  if (result.contains("mouth_smile_before")) {
    RecordProperty("mouth_smile_before", std::to_string(result["mouth_smile_before"].get<double>()));
    RecordProperty("mouth_smile_after", std::to_string(result["mouth_smile_after"].get<double>()));
  }
  for (const char* shot : {"01-open.png", "02-failed-job.png", "03-animated.png", "04-played.png", "05-selected.png",
                           "06-invalid-edit.png", "07-retimed.png", "08-added.png", "09-edited.png", "10-regenerated.png",
                           "11-avatar.png"})
    EXPECT_TRUE(fs::exists(work / "shots" / shot)) << shot;
}

}  // namespace
}  // namespace t2s
