// The workspace is the only place where request words become paths: ids and file names from
// fixed forms, and resolve_inside() for the page's files.
#include <gtest/gtest.h>

#include <filesystem>

#include "test-support.h"
#include "think2sing/server/workspace.h"

namespace t2s {
namespace {
namespace fs = std::filesystem;

TEST(Workspace, SongIdsAreMadeByTheServerAndCheckedStrictly) {
  Workspace w(test::scratch_dir("server-workspace-ids"));
  const std::string id = w.create_song();
  EXPECT_TRUE(Workspace::is_song_id(id)) << id;
  EXPECT_TRUE(w.song_dir(id).has_value());
  EXPECT_NE(w.create_song(), id);
  for (const char* bad : {"", "..", "../../etc/passwd", "0123456789abcdeF", "0123456789abcde", "0123456789abcdef0",
                          "/etc/passwd", "0123456789abcd/."}) {
    EXPECT_FALSE(Workspace::is_song_id(bad)) << bad;
    EXPECT_FALSE(w.song_dir(bad).has_value()) << bad;
  }
  EXPECT_FALSE(w.song_dir("0123456789abcdef").has_value()) << "well-formed but never created";
}

TEST(Workspace, RunFilesComeFromAFixedList) {
  Workspace w(test::scratch_dir("server-workspace-files"));
  const std::string id = w.create_song();
  auto glb = w.run_file(id, 2, "head.glb");
  ASSERT_TRUE(glb.has_value());
  EXPECT_EQ(*glb, w.root() / "songs" / id / "runs" / "2" / "head.glb");
  for (const char* bad : {"../song.json", "song.json", "audio.flac", "/etc/passwd", "head.glb/..", ".."})
    EXPECT_FALSE(w.run_file(id, 1, bad).has_value()) << bad;
  EXPECT_FALSE(w.run_file(id, 0, "head.glb").has_value());
  EXPECT_FALSE(w.run_file(id, -1, "head.glb").has_value());
}

TEST(Workspace, ResolveInsideRejectsEveryWayOut) {
  const fs::path root = test::scratch_dir("server-workspace-resolve");
  fs::create_directories(root / "web" / "assets");
  test::write_file(root / "web" / "index.html", "<!doctype html>");
  test::write_file(root / "secret.txt", "secret");
  fs::create_symlink(root / "secret.txt", root / "web" / "link.txt");
  fs::create_directory_symlink(root, root / "web" / "up");
  const fs::path web = root / "web";

  auto ok = resolve_inside(web, "assets/app.js");
  ASSERT_TRUE(ok.has_value());
  EXPECT_EQ(*ok, fs::canonical(web) / "assets" / "app.js");
  EXPECT_TRUE(resolve_inside(web, "index.html").has_value());
  for (const char* bad : {"", "/etc/passwd", "../secret.txt", "assets/../../secret.txt", "assets/../index.html", "./index.html",
                          "assets//app.js", "..", "assets\\..\\..\\secret.txt", "link.txt", "up/secret.txt"})
    EXPECT_FALSE(resolve_inside(web, bad).has_value()) << bad;
  EXPECT_FALSE(resolve_inside(web, std::string_view("index.html\0x", 12)).has_value());
}

}  // namespace
}  // namespace t2s
