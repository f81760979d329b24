#include "think2sing/pipeline/animate-job.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <utility>

#include "think2sing/annotate/subtitle-validator.h"
#include "think2sing/audio/analysis.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/eval/seam.h"
#include "think2sing/export/gltf-export.h"
#include "think2sing/export/livelink-csv.h"
#include "think2sing/export/avatar.h"
#include "think2sing/head/display-head.h"
#include "think2sing/head/head-model.h"
#include "think2sing/pipeline/song-inputs.h"
#include "think2sing/model/model-bundle.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/reasoning/llm-reasoner.h"
#include "think2sing/reasoning/sing-cot.h"
#include "think2sing/render/preview-video.h"
#include "think2sing/retrieval/agra-index.h"
#include "think2sing/runtime/build-info.h"

namespace t2s {
namespace fs = std::filesystem;

namespace {
// The first two lines of build_info(): libtorch version/CUDA and threads (the rest is its build flags).
std::string compute_summary() {
  const std::string info = build_info();
  std::size_t end = info.find('\n');
  if (end != std::string::npos) end = info.find('\n', end + 1);
  return info.substr(0, end);
}

class StageClock {
 public:
  explicit StageClock(const std::function<Progress(const std::string&)>& factory) : factory_(factory) {}
  Progress start(const std::string& stage) {
    stop();
    stage_ = stage;
    t0_ = std::chrono::steady_clock::now();
    return factory_ ? factory_(stage) : Progress();
  }
  void stop() {
    if (stage_.empty()) return;
    timings_[stage_] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    stage_.clear();
  }
  const nlohmann::json& timings() const { return timings_; }

 private:
  const std::function<Progress(const std::string&)>& factory_;
  std::string stage_;
  std::chrono::steady_clock::time_point t0_;
  nlohmann::json timings_ = nlohmann::json::object();
};
}  // namespace

AnimateResult run_animate(const AnimateRequest& r, const std::function<Progress(const std::string&)>& stage_progress) {
  const auto t_start = std::chrono::steady_clock::now();
  if (r.output_dir.empty()) throw UserError("animate: an output directory is required");
  // Load everything that can fail on a bad file before the long stages run.
  const ModelBundle bundle = resolve_model(r.model);
  const Generator generator = Generator::load(bundle.model, r.device);
  const auto head = load_head_model(generator.head_model());
  // The head shown (head.glb, the preview): loaded now, so that a missing head file fails first.
  shown_head(head, r.head);
  std::optional<AvatarFile> avatar;  // read once: a bad avatar fails before the long stages
  if (!r.avatar.empty()) avatar.emplace(r.avatar);
  std::vector<MotionSubtitle> edited;
  if (!r.subtitles.empty()) edited = load_motion_subtitles(r.subtitles);
  std::unique_ptr<AgraIndex> index;
  const fs::path index_path = !r.index.empty() ? r.index : bundle.index;
  if (r.subtitles.empty() && !index_path.empty()) index = std::make_unique<AgraIndex>(index_path);
  fs::create_directories(r.output_dir);

  StageClock clock(stage_progress);
  AnimateResult result;
  auto wrote = [&](const fs::path& p) { result.files.push_back(p); };

  // 1. analysis, with the training corpus's global levels (an unseen singer, paper §AGRA)
  std::optional<DescriptorThresholds> thresholds;
  if (index) thresholds = index->thresholds();
  else if (!bundle.thresholds.empty()) thresholds = load_thresholds(bundle.thresholds);
  const SongSource song{r.audio, r.vocals, r.separate_vocals, r.lyrics, r.language};
  const Analysis analysis = analyze_audio(r.audio, song_analysis_options(song, r.generate, thresholds), clock.start("analyze"));
  result.duration = analysis.duration;
  write_file_atomic(r.output_dir / "analysis.json", analysis_json(analysis).dump(2) + "\n");
  wrote(r.output_dir / "analysis.json");

  // 2. motion subtitles
  clock.start("subtitles");
  nlohmann::json subtitles_info;
  nlohmann::json region_guidance = nlohmann::json::object();  // the weight each region was generated with
  for (Region region : kAllRegions)
    region_guidance[std::string(region_name(region))] = r.generate.region_weight(static_cast<std::size_t>(region));
  std::vector<MotionSubtitle> subtitles;
  if (!r.subtitles.empty()) {
    ValidationRules rules;
    rules.duration = analysis.duration;
    for (const auto& issue : validate_subtitles(edited, rules))
      log_warn("{}", format_issue(issue, r.subtitles.string()));
    subtitles = edited;
    subtitles_info = {{"source", "edited"}, {"file", r.subtitles.string()}};
  } else {
    std::unique_ptr<LlmClient> client;
    std::unique_ptr<SingCotBackend> backend;
    if (r.llm) {
      client = std::make_unique<LlmClient>(*r.llm);
      backend = make_llm_reasoner(*client);
    } else {
      backend = make_offline_reasoner();
    }
    SingCotOptions options;
    options.retrieval = index ? RetrievalMode::kAgra : RetrievalMode::kNone;
    options.rounds = r.rounds;
    const SingCotResult cot = run_sing_cot(sing_cot_input(analysis), index.get(), *backend, options);
    subtitles = cot.subtitles;
    subtitles_info = {{"source", "sing-cot"},         {"backend", cot.backend},
                      {"retrieval", std::string(retrieval_mode_name(options.retrieval))},
                      {"index", index ? index->path().string() : ""},
                      {"passed_round", cot.passed_round}, {"rounds_run", cot.rounds_run},
                      {"song_emotion", std::string(emotion_name(cot.emotion.song))}};
  }
  write_file_atomic(r.output_dir / "subtitles.srt", write_motion_subtitles(subtitles));
  wrote(r.output_dir / "subtitles.srt");

  // 3. generator + Intensity2Motion
  const ArticulationInput articulation = articulation_input(analysis);
  GenerateOptions generate = song_generate_options(analysis, r.generate, r.articulate ? &articulation : nullptr);
  GenerateReport report;
  generate.report = &report;
  const MotionSequence motion = generator.generate(analysis.frames, subtitles, generate, clock.start("generate"));
  write_motion(r.output_dir / "motion.npz", motion);
  wrote(r.output_dir / "motion.npz");

  // 4. exports
  clock.start("export");
  const ShownMotion shown = show_motion(motion, r.head);
  write_glb(r.output_dir / "head.glb", shown.motion, *shown.head);
  wrote(r.output_dir / "head.glb");
  nlohmann::json avatar_info = nullptr;
  if (avatar) {
    const AvatarReport report = std::move(*avatar).write_driven(r.output_dir / "avatar.glb", motion, *head);
    log_info("{}", avatar_summary(report, r.avatar));
    wrote(r.output_dir / "avatar.glb");
    avatar_info = {{"file", r.avatar.string()}, {"channels", report.found_names()}, {"missing", report.missing_names()},
                   {"head_node", report.head_node}};
  }
  if (!head->expression_names().empty()) {
    write_livelink_csv(r.output_dir / "livelink.csv", motion, *head);
    wrote(r.output_dir / "livelink.csv");
  } else {
    log_warn("livelink.csv skipped: Live Link Face needs the built-in head's ARKit blendshapes, not {}", head->id());
  }

  // 5. preview video
  if (r.video) {
    PreviewVideoOptions video;
    video.audio = r.audio;
    video.subtitles = subtitles;
    render_preview_video(r.output_dir / "preview.mp4", shown.motion, *shown.head, video, clock.start("video"));
    wrote(r.output_dir / "preview.mp4");
  }
  clock.stop();

  // how far the jaw stage treated the voice as live (motion/jaw-voicing.h), and why
  nlohmann::json jaw_live = nullptr;
  if (report.voice_features) jaw_live = {{"pitch_liveliness_st", report.voice_liveliness}, {"weight", report.live_weight}};
  const int overlap = generator.overlap(r.generate);
  const std::vector<int> starts = window_starts(static_cast<int>(motion.frames()), generator.window(), overlap);
  std::vector<int> joins;  // where a window's contribution starts (cross-fade begins) or the previous one ends
  for (std::size_t w = 1; w < starts.size(); ++w) {
    joins.push_back(starts[w]);
    joins.push_back(starts[w - 1] + std::min(generator.window(), static_cast<int>(motion.frames())));
  }
  const SeamStats seam = seam_statistic(motion, joins);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  nlohmann::json run = {
      {"think2sing_version", THINK2SING_VERSION},
      {"compute", compute_summary()},
      {"audio", r.audio.string()},
      {"lyrics", r.lyrics.string()},
      {"lyrics_source", analysis.lyrics_source},
      {"duration_s", analysis.duration},
      {"model", {{"file", bundle.model.string()}, {"parameters", generator.parameters()},
                 {"trained_steps", generator.trained_steps()}, {"variant", variant_name(generator.config().variant)},
                 {"head_model", generator.head_model()}, {"window_frames", generator.window()}}},
      {"subtitles", subtitles_info},
      {"shown_head", shown.head->id()},
      {"avatar", avatar_info},
      {"generate", {{"seed", r.generate.seed}, {"guidance", r.generate.guidance}, {"region_guidance", region_guidance},
                    {"steps", r.generate.steps}, {"jaw_follows_voice", r.generate.jaw_follows_voice},
                    {"jaw_live_voice", jaw_live},
                    {"articulation", generate.articulation ? nlohmann::json{{"phonemes", articulation.phones.size()},
                                                                            {"language", analysis.language},
                                                                            {"unknown_words", analysis.unknown_words.size()}}
                                                           : nlohmann::json(nullptr)},
                    {"overlap_frames", overlap},
                    {"windows", starts.size()},
                    {"seam", {{"joins", seam.joins}, {"seamless", seam.seamless()},
                              {"mean_join_velocity", seam.mean_join}, {"mean_inside_velocity", seam.mean_inside},
                              {"joins_above_p99_inside", seam.joins_above_p99},
                              {"max_join_velocity", seam.max_join}, {"p99_inside_velocity", seam.p99_inside}}},
                    {"frames", motion.frames()}, {"fps", motion.fps}}},
      {"timings_s", clock.timings()},
      {"total_s", total},
      {"real_time_factor", analysis.duration > 0 ? total / analysis.duration : 0.0},
  };
  nlohmann::json files = nlohmann::json::array();
  for (const auto& f : result.files) files.push_back(f.filename().string());
  run["files"] = files;
  write_file_atomic(r.output_dir / "run.json", run.dump(2) + "\n");
  result.files.push_back(r.output_dir / "run.json");
  result.run = std::move(run);
  return result;
}

}  // namespace t2s
