// `think2sing export` end to end: the real binary on a sung-looking motion, then the glb checked
// by Khronos' glTF-Validator and played by three.js (GLTFLoader + AnimationMixer) in headless
// Chromium, and compared with the OBJ frames of the same motion (HeadModel::vertices()).
// Needs node, the npm packages of tests/export/js (npm ci) and Debian's chromium; fails (does not
// skip) with the command to run when one is missing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "export-fixtures.h"
#include "avatar-fixtures.h"
#include "glb-reader.h"
#include "test-support.h"
#include "think2sing/export/livelink-csv.h"
#include "think2sing/export/obj-sequence.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {
namespace {

const std::filesystem::path kJsDir = std::filesystem::path(T2S_SOURCE_DIR) / "tests" / "export" / "js";

// Empty when node, the npm packages and chromium are all there; else what to run.
std::string missing_tools() {
  if (test::run_command("node --version").exit_code != 0) return "node is not installed: apt-get install -y nodejs npm";
  for (const char* pkg : {"gltf-validator", "three", "playwright-core"}) {
    if (!std::filesystem::exists(kJsDir / "node_modules" / pkg / "package.json")) {
      return std::string("npm package '") + pkg + "' is missing: run `npm ci --prefix " + kJsDir.string() + "`";
    }
  }
  if (!std::filesystem::exists("/usr/bin/chromium")) return "chromium is missing: run `apt-get install -y chromium` (scripts/setup.sh)";
  return {};
}

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// A CSV file's cells, row by row (no quoting: livelink.csv has none).
std::vector<std::vector<std::string>> csv_rows(const std::filesystem::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream csv(test::read_file(path));
  for (std::string line; std::getline(csv, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// The OBJ frame's vertices [V * 3].
std::vector<double> obj_vertices(const std::filesystem::path& path) {
  std::vector<double> v;
  std::stringstream ss(test::read_file(path));
  for (std::string line; std::getline(ss, line);) {
    if (line.rfind("v ", 0) != 0) continue;
    std::stringstream ls(line.substr(2));
    double x, y, z;
    ls >> x >> y >> z;
    v.insert(v.end(), {x, y, z});
  }
  return v;
}

double max_distance(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i + 2 < std::min(a.size(), b.size()); i += 3) {
    worst = std::max(worst, std::sqrt((a[i] - b[i]) * (a[i] - b[i]) + (a[i + 1] - b[i + 1]) * (a[i + 1] - b[i + 1]) +
                                      (a[i + 2] - b[i + 2]) * (a[i + 2] - b[i + 2])));
  }
  return worst;
}

class ExportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    motion_ = test::singing_motion(4.0, 30.0f);
    write_motion(dir_ / "motion.npz", motion_);
  }
  // Runs node SCRIPT ARGS in tests/export/js; fails the test with the command to run if tools lack.
  test::RunResult node(const std::string& script, const std::string& args) {
    return test::run_command("cd " + q(kJsDir) + " && node " + script + " " + args + " 2>&1");
  }
  // `think2sing export MOTION EXTRA` as glb into `glb` and as obj-seq into dir_/obj.
  bool export_glb_and_obj(const std::filesystem::path& motion, const std::string& extra, const std::filesystem::path& glb) {
    for (const auto& [format, out] : {std::pair{"glb", glb}, std::pair{"obj-seq", dir_ / "obj"}}) {
      const auto r = test::run_think2sing("export " + q(motion) + " --format " + format + extra + " -o " + q(out));
      if (r.exit_code != 0) {
        ADD_FAILURE() << format << ": " << r.output;
        return false;
      }
    }
    return true;
  }
  // Khronos glTF-Validator's report on `glb`, which must have no errors and no warnings (the
  // messages are listed on failure).
  nlohmann::json validate(const std::filesystem::path& glb) {
    const auto r = node("validate.mjs", q(glb));
    if (r.exit_code != 0) {
      ADD_FAILURE() << r.output;
      return nlohmann::json::object();
    }
    auto report = nlohmann::json::parse(r.output);
    EXPECT_EQ(report["numErrors"], 0) << report["messages"].dump(1);
    EXPECT_EQ(report["numWarnings"], 0) << report["messages"].dump(1);
    return report;
  }
  std::filesystem::path dir_;
  MotionSequence motion_;
};

TEST_F(ExportCli, GlbPassesGltfValidatorAndPlaysInThreeJs) {
  const std::string missing = missing_tools();
  ASSERT_TRUE(missing.empty()) << missing;
  const auto glb = dir_ / "motion.glb";
  ASSERT_TRUE(export_glb_and_obj(dir_ / "motion.npz", " --head t2s-head-v1", glb));
  const auto report = validate(glb);
  ASSERT_FALSE(report.empty());
  RecordProperty("validator", report["validatorVersion"].get<std::string>() + ": " + std::to_string(report["numErrors"].get<int>()) +
                                  " errors, " + std::to_string(report["numWarnings"].get<int>()) + " warnings, " +
                                  std::to_string(report["numInfos"].get<int>()) + " infos, " +
                                  std::to_string(report["numHints"].get<int>()) + " hints");
  EXPECT_EQ(report["info"]["animationCount"], 1);
  EXPECT_EQ(report["info"]["hasMorphTargets"], true);
  EXPECT_EQ(report["info"]["hasSkins"], true);

  // The jaw opens fully (0.3 rad) at t = 1/3 s + k 4/3 s: frame 50 (t = 5/3 s) is a peak.
  const std::size_t peak = 50, other = 77;
  ASSERT_NEAR(motion_.jaw_pose[peak * 3], 0.3f, 1e-4f);
  const std::string times = std::to_string(peak / 30.0) + "," + std::to_string(other / 30.0) + ",0.5";
  const auto out = dir_ / "three.json";
  const auto r = node("three-check.mjs", q(glb) + " " + times + " " + q(out) + " " + q(dir_ / "three.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto three = nlohmann::json::parse(test::read_file(out));
  EXPECT_TRUE(three["pageErrors"].empty()) << three["pageErrors"].dump();
  EXPECT_EQ(three["morphTargets"], motion_.num_expressions);
  EXPECT_NEAR(three["duration"].get<double>(), (motion_.frames() - 1) / 30.0, 1e-5);

  const auto head = make_builtin_head();
  const int smile = test::expression_index(*head, "mouthSmileLeft");
  const std::size_t e = motion_.num_expressions;
  for (std::size_t s = 0; s < 2; ++s) {
    const std::size_t t = s == 0 ? peak : other;
    const auto& sample = three["samples"][s];
    // The morph influence the mixer set is the motion's coefficient.
    EXPECT_NEAR(sample["morph"]["mouthSmileLeft"].get<double>(), motion_.expression[t * e + smile], 1e-4) << "frame " << t;
    EXPECT_NEAR(sample["morph"]["browInnerUp"].get<double>(),
                motion_.expression[t * e + test::expression_index(*head, "browInnerUp")], 1e-4);
    // The jaw bone turned by the jaw pose about x.
    const auto jq = sample["bones"]["jaw"].get<std::vector<double>>();
    EXPECT_NEAR(2.0 * std::asin(jq[0]), motion_.jaw_pose[t * 3], 1e-4) << "frame " << t;
    EXPECT_NEAR(jq[1], 0.0, 1e-6);
    EXPECT_NEAR(jq[2], 0.0, 1e-6);
    // three.js' CPU skinning of every vertex equals the head's own evaluation (OBJ frame).
    const double err = max_distance(sample["vertices"].get<std::vector<double>>(), obj_vertices(dir_ / "obj" / obj_frame_name(t)));
    EXPECT_LT(err, 1e-5) << "frame " << t << ": three.js vertices differ by " << err * 1e3 << " mm";
    RecordProperty("three_max_vertex_error_mm_frame_" + std::to_string(t), std::to_string(err * 1e3));
  }
  // Between keyframes (t = 0.5 s = frame 15 exactly) too.
  EXPECT_NEAR(three["samples"][2]["morph"]["mouthSmileLeft"].get<double>(), motion_.expression[15 * e + smile], 1e-4);
}

// By default the glb shows the motion on the ICT head: its 52 ARKit targets by name, the morph
// weights three.js plays are livelink.csv's columns (jawOpen from the jaw pose included), and the
// skinned vertices (the neck's rotation) are the head's own evaluation, as the OBJ sequence writes it.
TEST_F(ExportCli, IctHeadGlbCarriesTheArkitTargetsAndLiveLinksWeights) {
  const std::string missing = missing_tools();
  ASSERT_TRUE(missing.empty()) << missing;
  const auto glb = dir_ / "ict.glb";
  ASSERT_TRUE(export_glb_and_obj(dir_ / "motion.npz", "", glb));
  ASSERT_FALSE(validate(glb).empty());
  auto r = test::run_think2sing("export " + q(dir_ / "motion.npz") + " --format livelink -o " + q(dir_ / "take.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const test::Glb parsed = test::parse_glb(test::read_file(glb));
  const auto& names = parsed.json.at("meshes")[0].at("extras").at("targetNames");
  ASSERT_EQ(names.size(), kArkitChannels);
  for (std::string_view channel : arkit_channel_names()) {
    EXPECT_NE(std::find(names.begin(), names.end(), std::string(channel)), names.end()) << channel;
  }

  const std::size_t peak = 50, other = 77;
  const std::string times = std::to_string(peak / 30.0) + "," + std::to_string(other / 30.0);
  const auto out = dir_ / "three.json";
  r = node("three-check.mjs", q(glb) + " " + times + " " + q(out) + " " + q(dir_ / "three.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto three = nlohmann::json::parse(test::read_file(out));
  EXPECT_EQ(three["morphTargets"], kArkitChannels);
  const auto rows = csv_rows(dir_ / "take.csv");
  for (std::size_t s = 0; s < 2; ++s) {
    const std::size_t t = s == 0 ? peak : other;
    const auto& sample = three["samples"][s];
    for (std::size_t c = 0; c < kArkitChannels; ++c) {
      const std::string name(arkit_channel_names()[c]);
      EXPECT_NEAR(sample["morph"][name].get<double>(), std::stod(rows[t + 1][c + 2]), 1e-4) << name << " at frame " << t;
    }
    EXPECT_GT(sample["morph"]["jawOpen"].get<double>(), 0.05) << "the jaw pose opens the ICT head's jawOpen";
    const double err = max_distance(sample["vertices"].get<std::vector<double>>(), obj_vertices(dir_ / "obj" / obj_frame_name(t)));
    EXPECT_LT(err, 1e-5) << "frame " << t << ": three.js vertices differ by " << err * 1e3 << " mm";
  }
}

// --avatar on the three kinds of avatar file creators bring (avatar-fixtures.h): the output
// validates; every accessor, bufferView, mesh, material, texture, image and node of the input is
// there unchanged and its binary chunk is a byte-for-byte prefix; the animated weight of each
// target is livelink.csv's column of its channel on every frame; channels the avatar lacks are
// reported by name and get no target; the head bone turns by the motion's head rotation.
TEST_F(ExportCli, AvatarsAreDrivenUntouchedButForAnAnimation) {
  const std::string missing = missing_tools();
  ASSERT_TRUE(missing.empty()) << missing;
  auto r = test::run_think2sing("export " + q(dir_ / "motion.npz") + " --format livelink -o " + q(dir_ / "take.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = csv_rows(dir_ / "take.csv");
  const auto kit = [] {  // the ICT kit's own 51 (it has no tongueOut)
    std::vector<std::string> c;
    for (std::string_view n : arkit_channel_names()) if (n != "tongueOut") c.emplace_back(n);
    return c;
  }();
  const std::vector<std::string> perfect_sync = {"jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthSmileLeft",
                                                 "mouthSmileRight", "eyeBlinkLeft", "eyeBlinkRight", "browInnerUp",
                                                 "browDownLeft", "browDownRight", "mouthLowerDownLeft", "mouthLowerDownRight"};
  struct Case {
    test::AvatarKind kind;
    std::vector<std::string> channels;
    const char* file;
  };
  for (const Case& c : {Case{test::AvatarKind::kGlb, kit, "kit.glb"}, Case{test::AvatarKind::kVrm1, perfect_sync, "sync1.vrm"},
                        Case{test::AvatarKind::kVrm0, perfect_sync, "sync0.vrm"}}) {
    SCOPED_TRACE(c.file);
    const std::string in_bytes = test::make_avatar(c.kind, c.channels);
    const auto in_path = dir_ / c.file, out_path = dir_ / (std::string("driven-") + c.file);
    test::write_file(in_path, in_bytes);
    r = test::run_think2sing("export " + q(dir_ / "motion.npz") + " --format glb --avatar " + q(in_path) + " -o " + q(out_path));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(std::to_string(c.channels.size()) + " of 52 ARKit channels"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("tongueOut"), std::string::npos) << "the missing channels are named: " << r.output;
    EXPECT_NE(r.output.find("head turned by bone 'Head'"), std::string::npos) << r.output;

    const auto v = node("validate.mjs", q(out_path));
    ASSERT_EQ(v.exit_code, 0) << v.output;
    const auto report = nlohmann::json::parse(v.output.substr(v.output.find('{')));
    EXPECT_EQ(report["numErrors"], 0) << report["messages"].dump(1);

    const test::Glb in = test::parse_glb(in_bytes), out = test::parse_glb(test::read_file(out_path));
    ASSERT_GE(out.bin.size(), in.bin.size());
    EXPECT_EQ(out.bin.substr(0, in.bin.size()), in.bin) << "the input's binary chunk is kept byte for byte";
    for (const char* key : {"meshes", "materials", "textures", "images", "samplers", "nodes", "scenes", "extensions"}) {
      EXPECT_EQ(out.json.value(key, nlohmann::json()), in.json.value(key, nlohmann::json())) << key;
    }
    for (const char* key : {"accessors", "bufferViews"}) {
      ASSERT_GE(out.json[key].size(), in.json[key].size());
      for (std::size_t i = 0; i < in.json[key].size(); ++i) EXPECT_EQ(out.json[key][i], in.json[key][i]) << key << " " << i;
    }
    const auto& anim = out.json["animations"].back();
    EXPECT_EQ(anim["name"], "think2sing");
    std::vector<double> weights, rotation;
    for (const auto& ch : anim["channels"]) {
      const auto values = test::glb_accessor(out, anim["samplers"][ch["sampler"].get<int>()]["output"].get<int>());
      if (ch["target"]["path"] == "weights") {
        EXPECT_EQ(ch["target"]["node"], 4);
        weights = values;
      } else if (ch["target"]["path"] == "rotation") {
        EXPECT_EQ(ch["target"]["node"], 3);
        rotation = values;
      }
    }
    const std::size_t n = c.channels.size(), frames = motion_.frames();
    ASSERT_EQ(weights.size(), frames * n) << "one weight per existing target: none invented";
    for (std::size_t t = 0; t < frames; ++t) {
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t column = *arkit_channel(c.channels[k]) + 2;
        ASSERT_NEAR(weights[t * n + k], std::stod(rows[t + 1][column]), 1e-3) << c.channels[k] << " frame " << t;
      }
    }
    // The head's world rotation is the motion's head rotation applied to its rest pose (Neck and
    // Head turn about z at rest, under an Armature/Hips pair that cancels): W_t = D_t * W_rest.
    ASSERT_EQ(rotation.size(), frames * 4);
    const Eigen::Quaterniond neck_rest(0.995, 0.0, 0.0, 0.0998), head_rest(0.995, 0.0, 0.0, -0.0998);
    const Eigen::Quaterniond world_rest = (neck_rest * head_rest).normalized();
    for (std::size_t t : {std::size_t{10}, std::size_t{37}, frames - 1}) {
      const Eigen::Quaterniond local(rotation[t * 4 + 3], rotation[t * 4], rotation[t * 4 + 1], rotation[t * 4 + 2]);
      const Eigen::Quaterniond world = neck_rest.normalized() * local;
      auto aa = [](const float* a) {
        const Eigen::Vector3d x(a[0], a[1], a[2]);
        return x.norm() < 1e-12 ? Eigen::Quaterniond::Identity() : Eigen::Quaterniond(Eigen::AngleAxisd(x.norm(), x / x.norm()));
      };
      Eigen::Quaterniond d = aa(&motion_.global_pose[t * 3]) * aa(&motion_.neck_pose[t * 3]);
      if (c.kind == test::AvatarKind::kVrm0) d = Eigen::Quaterniond(d.w(), -d.x(), d.y(), -d.z());  // VRM 0.x faces -z
      EXPECT_LT(world.angularDistance(d * world_rest), 1e-4) << "frame " << t;
    }
  }
}

TEST_F(ExportCli, FlameHeadGlbValidatesAndSkinsWithMovingJoints) {
  const std::string missing = missing_tools();
  ASSERT_TRUE(missing.empty()) << missing;
  const auto flame = dir_ / "flame.npz";
  test::write_flame_npz(flame, test::flame_like_data(false));
  MotionSequence m = motion_;
  m.expression_names.clear();
  m.head_model = "flame2020";
  write_motion(dir_ / "flame-motion.npz", m);
  // The motion names a FLAME head: without --head flame:PATH there is nothing to load.
  auto r = test::run_think2sing("export " + q(dir_ / "flame-motion.npz") + " --format glb -o " + q(dir_ / "x.glb"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--head flame:"), std::string::npos) << r.output;
  const auto glb = dir_ / "flame.glb";
  ASSERT_TRUE(export_glb_and_obj(dir_ / "flame-motion.npz", " --head flame:" + flame.string(), glb));
  ASSERT_FALSE(validate(glb).empty());

  const auto out = dir_ / "three.json";
  r = node("three-check.mjs", q(glb) + " " + std::to_string(50 / 30.0) + " " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto three = nlohmann::json::parse(test::read_file(out));
  EXPECT_TRUE(three["samples"][0]["morph"].contains("exp_000"));
  const double err = max_distance(three["samples"][0]["vertices"].get<std::vector<double>>(), obj_vertices(dir_ / "obj" / obj_frame_name(50)));
  EXPECT_LT(err, 1e-5) << "three.js vertices differ by " << err * 1e3 << " mm";
}

TEST_F(ExportCli, LiveLinkAndObjSequenceAndHeadChecks) {
  auto r = test::run_think2sing("export " + q(dir_ / "motion.npz") + " --format livelink -o " + q(dir_ / "take.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::stringstream csv(test::read_file(dir_ / "take.csv"));
  std::size_t lines = 0;
  for (std::string line; std::getline(csv, line);) {
    if (lines == 0) {
      EXPECT_EQ(line.rfind("Timecode,BlendShapeCount,EyeBlinkLeft,", 0), 0u) << line;
    }
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 62) << "line " << lines;
    ++lines;
  }
  EXPECT_EQ(lines, motion_.frames() + 1);

  r = test::run_think2sing("export " + q(dir_ / "motion.npz") + " --format obj-seq -o " + q(dir_ / "obj"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& f : std::filesystem::directory_iterator(dir_ / "obj")) ++files;
  EXPECT_EQ(files, motion_.frames());

  // A FLAME head: Live Link refuses; a built-in motion with a FLAME head is a mismatch.
  const auto flame = dir_ / "flame.npz";
  test::write_flame_npz(flame, test::flame_like_data(false));
  r = test::run_think2sing("export " + q(dir_ / "motion.npz") + " --format glb --head flame:" + flame.string() + " -o " + q(dir_ / "m.glb"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("was made for head 't2s-head-v1'"), std::string::npos) << r.output;
  MotionSequence m = motion_;
  m.expression_names.clear();
  m.head_model = "unknown";
  write_motion(dir_ / "unknown.npz", m);
  r = test::run_think2sing("export " + q(dir_ / "unknown.npz") + " --format livelink --head flame:" + flame.string() + " -o " +
                           q(dir_ / "f.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("needs a head with ARKit blendshapes"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "f.csv"));
  r = test::run_think2sing("export " + q(dir_ / "unknown.npz") + " --format glb -o " + q(dir_ / "u.glb"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--head"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace t2s
