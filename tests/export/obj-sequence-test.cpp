// OBJ sequences: one file per frame across block boundaries, vertices = HeadModel::vertices().
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "export-fixtures.h"
#include "test-support.h"
#include "think2sing/core/error.h"
#include "think2sing/export/mesh-normals.h"
#include "think2sing/export/obj-sequence.h"
#include "think2sing/head/builtin-head.h"

namespace t2s {
namespace {

struct Obj {
  std::vector<float> v, vn;
  std::vector<std::array<int, 3>> f;  // 0-based, from the v index of each corner
  bool normals_match_vertices = true;  // every corner's vn index equals its v index
};

Obj read_obj(const std::filesystem::path& path) {
  Obj o;
  std::stringstream ss(test::read_file(path));
  for (std::string line; std::getline(ss, line);) {
    std::stringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v" || tag == "vn") {
      for (int c = 0; c < 3; ++c) {
        float x;
        ls >> x;
        (tag == "v" ? o.v : o.vn).push_back(x);
      }
    } else if (tag == "f") {
      std::array<int, 3> tri{};
      for (int c = 0; c < 3; ++c) {
        std::string corner;
        ls >> corner;
        const auto slash = corner.find("//");
        tri[c] = std::stoi(corner.substr(0, slash)) - 1;
        if (slash == std::string::npos || std::stoi(corner.substr(slash + 2)) - 1 != tri[c]) o.normals_match_vertices = false;
      }
      o.f.push_back(tri);
    }
  }
  return o;
}

TEST(ObjSequence, OneFilePerFrameWithTheHeadsVertices) {
  const auto head = make_builtin_head();
  const MotionSequence motion = test::singing_motion(70.0 / 30.0, 30.0f);  // 70 frames: two blocks
  ASSERT_EQ(motion.frames(), 70u);
  const auto dir = test::scratch_dir("obj-seq") / "frames";  // created by the writer
  std::vector<std::int64_t> steps;
  write_obj_sequence(dir, motion, *head, Progress([&](std::int64_t s, std::int64_t total, std::string_view) {
                       EXPECT_EQ(total, 70);
                       steps.push_back(s);
                     }));
  ASSERT_FALSE(steps.empty());
  EXPECT_EQ(steps.front(), 0);
  EXPECT_EQ(steps.back(), 70);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().extension(), ".obj") << entry.path();
  }
  EXPECT_EQ(files, 70u);
  EXPECT_EQ(obj_frame_name(69), "frame_000069.obj");

  const std::size_t v = head->num_vertices();
  for (std::size_t t : {0, 63, 64, 69}) {
    const Obj o = read_obj(dir / obj_frame_name(t));
    ASSERT_EQ(o.v.size(), v * 3);
    ASSERT_EQ(o.vn.size(), v * 3);
    ASSERT_EQ(o.f, head->faces());
    EXPECT_TRUE(o.normals_match_vertices);
    std::vector<float> ref(v * 3), ref_n(v * 3);
    head->vertices(HeadModel::frame_pose(motion, t, {}), motion.expression.data() + t * motion.num_expressions,
                   motion.num_expressions, nullptr, 0, ref.data());
    vertex_normals(ref.data(), v, head->faces(), ref_n.data());
    for (std::size_t i = 0; i < v * 3; ++i) {
      ASSERT_NEAR(o.v[i], ref[i], 6e-7) << "frame " << t << " coordinate " << i;
      ASSERT_NEAR(o.vn[i], ref_n[i], 6e-6) << "frame " << t << " normal " << i;
    }
  }
}

TEST(ObjSequence, RefusesTooManyCoefficientsAndAFileAsDirectory) {
  const auto head = make_builtin_head();
  const auto dir = test::scratch_dir("obj-refuse");
  EXPECT_THROW(write_obj_sequence(dir / "a", MotionSequence::zeros(2, 99, 30.0f, "x"), *head, {}), UserError);
  test::write_file(dir / "file", "not a directory");
  EXPECT_THROW(write_obj_sequence(dir / "file", MotionSequence::zeros(2, 0, 30.0f, "x"), *head, {}), UserError);
}

TEST(MeshNormals, UnitOutwardAndAreaWeighted) {
  // A unit cube's corner: three faces meet; each corner normal points along the diagonal.
  const std::vector<float> p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 5, 5, 5};
  const std::vector<std::array<int, 3>> f = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}};  // outward = away from +xyz
  std::vector<float> n(15);
  vertex_normals(p.data(), 5, f, n.data());
  const float k = -1.0f / std::sqrt(3.0f);
  EXPECT_NEAR(n[0], k, 1e-6f);
  EXPECT_NEAR(n[1], k, 1e-6f);
  EXPECT_NEAR(n[2], k, 1e-6f);
  EXPECT_NEAR(n[3], 0.0f, 1e-6f);  // vertex 1 lies on the z=0 and y=0 faces
  EXPECT_NEAR(n[4], -std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(n[5], -std::sqrt(0.5f), 1e-6f);
  EXPECT_EQ(n[12], 0.0f);  // vertex 4 is on no face
  EXPECT_EQ(n[14], 1.0f);
}

}  // namespace
}  // namespace t2s
