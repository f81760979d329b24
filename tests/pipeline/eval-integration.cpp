// `think2sing eval` on a small synthetic dataset with the embedded default model.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test-support.h"

namespace t2s {
namespace {
namespace fs = std::filesystem;

TEST(EvalCommand, WritesThePaperTableWithMeanGtAndModelRows) {
  std::string error;
  const fs::path root = test::shared_test_data(
      "eval-corpus", {"synth --songs 3 --seed 41 -o {root}/corpus", "dataset build {root}/corpus -o {root}/data"}, &error);
  ASSERT_TRUE(error.empty()) << error;
  const fs::path out = test::scratch_dir("eval-command");
  auto r = test::run_think2sing("eval '" + (root / "data").string() + "' --split train -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| method | LVE (mm)"), std::string::npos) << r.output;
  const auto report = nlohmann::json::parse(test::read_file(out / "metrics.json"));
  const auto& rows = report.at("rows");
  ASSERT_EQ(rows.size(), 3u);
  const auto& mean_gt = rows[0].at("metrics");
  const auto& model = rows[1].at("metrics");
  EXPECT_EQ(rows[0].at("name"), "mean GT (static)");
  EXPECT_DOUBLE_EQ(mean_gt.at("freeze_rate_percent").get<double>(), 100.0);
  EXPECT_GT(mean_gt.at("lve_mm").get<double>(), 0.0);
  // on unseen synthetic songs (another seed than the model's corpus) the model with GT subtitles
  // is closer to the performer than the static pose (LVE 4.89 vs 5.13 mm, SND 0.48 vs 0.56 here)
  EXPECT_LT(model.at("lve_mm").get<double>(), mean_gt.at("lve_mm").get<double>()) << report.dump(2);
  EXPECT_LT(model.at("freeze_rate_percent").get<double>(), 100.0);
  EXPECT_LT(model.at("snd").get<double>(), mean_gt.at("snd").get<double>()) << report.dump(2);
  EXPECT_TRUE(fs::exists(out / "metrics.md"));
  const std::string html = test::read_file(out / "index.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  for (const char* region : {"eyebrows", "eyes", "mouth", "neck"}) EXPECT_NE(html.find(region), std::string::npos) << region;

  r = test::run_think2sing("eval '" + (root / "data").string() + "' --baselines all -o '" + (out / "x").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not built yet"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace t2s
