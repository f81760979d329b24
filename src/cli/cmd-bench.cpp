// think2sing bench: speed and memory figures of the main job on this machine (not pass/fail).
//   generator  frames/s of diffusion + Intensity2Motion at the default step count
//   animate    wall time and real-time factor of `animate` on a song, with and without video
//   render     preview renderer + encoder frames/s
//   memory     peak RSS of `animate --no-video` on a 10-minute song (a child process)
// The song is the bundled demo sung over and over to --duration seconds with its lyrics repeated
// (animate aligns them and sings their phonemes), or --song [--lyrics].
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "options.h"
#include "think2sing/audio/analysis.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/head/head-model.h"
#include "think2sing/io/text-file.h"
#include "think2sing/io/wav-file.h"
#include "think2sing/model/generator.h"
#include "think2sing/model/model-bundle.h"
#include "think2sing/pipeline/animate-job.h"
#include "think2sing/render/preview-video.h"
#include "think2sing/runtime/build-info.h"
#include "think2sing/runtime/machine-info.h"
#include "think2sing/runtime/op-profile.h"

namespace t2s::cli {
namespace {
namespace fs = std::filesystem;

struct BenchOptions {
  std::string what = "all";
  double seconds = 60.0;
  std::string song;
  std::string lyrics;
  std::string model;
  std::string output;
  bool profile = false;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The bundled song repeated to `seconds`, as a WAV in `dir`.
fs::path tiled_song(const fs::path& dir, double seconds) {
  const MonoAudio demo = read_mono_audio(fs::path(THINK2SING_SOURCE_DIR) / "data" / "demo" / "daisy.flac");
  std::vector<float> song;
  const std::size_t total = static_cast<std::size_t>(seconds * demo.sample_rate);
  while (song.size() < total) song.insert(song.end(), demo.samples.begin(), demo.samples.end());
  song.resize(total);
  const fs::path p = dir / fmt::format("song-{:.0f}s.wav", seconds);
  write_wav(p, song, demo.sample_rate);
  return p;
}

// The bundled song's lyrics once per whole or partial repetition of it in a song of `seconds`
// (plain text: animate aligns them and times their phonemes, as for a user's lyrics).
fs::path tiled_lyrics(const fs::path& dir, double seconds) {
  const fs::path demo = fs::path(THINK2SING_SOURCE_DIR) / "data" / "demo";
  const MonoAudio audio = read_mono_audio(demo / "daisy.flac");
  const double length = static_cast<double>(audio.samples.size()) / audio.sample_rate;
  const std::string text = read_text_file(demo / "daisy.txt");
  std::string all;
  for (double t = 0.0; t < seconds - 1.0; t += length) all += text + (text.empty() || text.back() == '\n' ? "" : "\n");
  const fs::path p = dir / fmt::format("song-{:.0f}s.txt", seconds);
  write_file_atomic(p, all);
  return p;
}

// Peak RSS (MiB) of `think2sing animate SONG --no-video` in a child process.
double animate_peak_rss_mib(const fs::path& song, const fs::path& out, const std::string& model) {
  std::vector<std::string> args = {"/proc/self/exe", "--quiet", "animate", song.string(), "--no-video", "-o", out.string()};
  if (!model.empty()) args.insert(args.end(), {"--model", model});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw InternalError("bench: fork failed");
  if (pid == 0) {
    ::execv("/proc/self/exe", argv.data());
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  if (::wait4(pid, &status, 0, &usage) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InternalError("bench: the animate child process failed");
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // kilobytes on Linux
}

// The generator once more under libtorch's profiler, on one thread (the profiler records the
// calling thread only): each op's self time, and the matrix products' work set against the timed run
// (`seconds`, at the bench's threads) and the machine's sgemm rate at those threads. The profiler
// slows every op several-fold, so its times give shares, not speed.
nlohmann::json profile_generator(const Generator& generator, const Analysis& analysis, const GenerateOptions& g,
                                 const MachineInfo& machine, double seconds) {
  const int threads = compute_threads();
  OpProfile p;
  {
    const RestoreComputeThreads restore;
    set_compute_threads(1);
    p = profile_ops([&] { generator.generate(analysis.frames, {}, g); });
  }
  const double achieved = p.gemm_gflop / seconds;  // GFLOP/s of matrix-product work over the timed run
  log_info("profile (one thread, under the profiler: {:.0f} ms): matrix products {:.1f} GFLOP, {:.0f} % of the ops' time; "
           "over the timed run ({} sampling workers) {:.1f} GFLOP/s = {:.0f} % of sgemm {:.0f} GFLOP/s on {} intra-op threads",
           p.wall_ms, p.gemm_gflop, 100.0 * p.gemm_ms / p.self_ms, parallel_workers(), achieved,
           100.0 * achieved / machine.sgemm_gflops, machine.sgemm_gflops, threads);
  nlohmann::json ops = nlohmann::json::array();
  for (std::size_t i = 0; i < p.ops.size() && i < 20; ++i) {
    const OpTime& op = p.ops[i];
    ops.push_back({{"op", op.name}, {"self_ms", op.self_ms}, {"share", op.self_ms / p.self_ms}, {"calls", op.calls},
                   {"gflop", op.gflop}});
    log_info("  {:<28} {:>5.1f} % {:>8} calls", op.name, 100.0 * op.self_ms / p.self_ms, op.calls);
  }
  return {{"profiled_wall_ms", p.wall_ms}, {"ops_self_ms", p.self_ms}, {"gemm_share", p.gemm_ms / p.self_ms},
          {"gemm_gflop", p.gemm_gflop}, {"gemm_gflops_over_timed_run", achieved}, {"sampling_workers", parallel_workers()},
          {"share_of_sgemm_peak", achieved / machine.sgemm_gflops}, {"top_ops", ops}};
}

void run_bench(const BenchOptions& o) {
  const bool all = o.what == "all";
  const fs::path dir = fs::temp_directory_path() / fmt::format("think2sing-bench-{}", ::getpid());
  fs::create_directories(dir);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{dir};
  const fs::path song = o.song.empty() ? tiled_song(dir, o.seconds) : fs::path(o.song);
  const fs::path lyrics = o.song.empty() ? tiled_lyrics(dir, o.seconds) : fs::path(o.lyrics);
  const ModelBundle bundle = resolve_model(o.model);
  const MachineInfo machine = describe_machine();
  nlohmann::json figures = {{"compute", build_info().substr(0, build_info().find('\n'))},
                            {"machine", {{"cpu", machine.cpu_model}, {"vector_isa", machine.vector_isa}, {"cores", machine.cores},
                                         {"compute_threads", machine.compute_threads}, {"sgemm_gflops", machine.sgemm_gflops}}},
                            {"cores", std::thread::hardware_concurrency()},
                            {"model", bundle.model.string()}};
  log_info("machine: {} ({}), {} cores, {} compute threads, sgemm 2048^3 {:.0f} GFLOP/s", machine.cpu_model,
           fmt::join(machine.vector_isa, " "), machine.cores, machine.compute_threads, machine.sgemm_gflops);

  if (all || o.what == "generator" || o.what == "render") {
    AnalysisOptions ao;
    if (!bundle.thresholds.empty()) ao.thresholds = load_thresholds(bundle.thresholds);
    const Analysis analysis = analyze_audio(song, ao);
    const Generator generator = Generator::load(bundle.model);
    GenerateOptions g;
    g.beats = analysis.beats.times;
    auto t0 = std::chrono::steady_clock::now();
    const MotionSequence motion = generator.generate(analysis.frames, {}, g);
    const double gen_s = seconds_since(t0);
    figures["generator"] = {{"frames", motion.frames()}, {"seconds", gen_s},
                            {"frames_per_s", static_cast<double>(motion.frames()) / gen_s},
                            {"ddim_steps", g.steps}, {"guidance", g.guidance}, {"parameters", generator.parameters()}};
    log_info("generator: {} frames in {:.2f} s = {:.0f} frames/s ({} DDIM steps)", motion.frames(), gen_s,
             motion.frames() / gen_s, g.steps);
    if (o.profile) figures["generator_profile"] = profile_generator(generator, analysis, g, machine, gen_s);
    if (all || o.what == "render") {
      const auto head = load_head_model(generator.head_model());
      PreviewVideoOptions v;
      v.audio = song;
      t0 = std::chrono::steady_clock::now();
      render_preview_video(dir / "render.mp4", motion, *head, v, {});
      const double s = seconds_since(t0);
      const auto frames = preview_frame_count(motion, v.fps);
      figures["render"] = {{"frames", frames}, {"seconds", s}, {"frames_per_s", frames / s}, {"size", v.size},
                           {"real_time_factor", s / motion.duration()}};
      log_info("render: {} frames at {}x{} in {:.2f} s = {:.1f} frames/s (real-time factor {:.2f})", frames, v.size,
               v.size, s, frames / s, s / motion.duration());
    }
  }
  if (all || o.what == "animate") {
    for (bool video : {false, true}) {
      AnimateRequest r;
      r.audio = song;
      r.lyrics = lyrics;
      r.model = o.model;
      r.video = video;
      r.output_dir = dir / (video ? "animate-video" : "animate");
      const AnimateResult result = run_animate(r);
      const double total = result.run.at("total_s").get<double>();
      figures[video ? "animate_video" : "animate_no_video"] = {
          {"audio_s", result.duration}, {"seconds", total}, {"real_time_factor", total / result.duration},
          {"timings_s", result.run.at("timings_s")}};
      log_info("animate{}: {:.1f} s of audio in {:.2f} s (real-time factor {:.3f})", video ? "" : " --no-video",
               result.duration, total, total / result.duration);
    }
  }
  if (all || o.what == "memory") {
    const fs::path ten = tiled_song(dir, 600.0);
    const double mib = animate_peak_rss_mib(ten, dir / "memory", o.model);
    figures["memory"] = {{"audio_s", 600.0}, {"peak_rss_mib", mib}};
    log_info("memory: animate --no-video of a 10-minute song peaks at {:.0f} MiB RSS", mib);
  }
  const std::string text = figures.dump(2) + "\n";
  if (o.output.empty()) fmt::print("{}", text);
  else write_file_atomic(o.output, text);
}
}  // namespace

void add_bench_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = root.add_subcommand("bench", "Benchmarks of the main job: generator, animate, renderer, memory");
  cmd->add_option("--what", o->what, "Which benchmark")
      ->check(CLI::IsMember({"all", "generator", "animate", "render", "memory"}));
  cmd->add_option("--duration", o->seconds, "Length of the test song (the bundled song repeated), seconds")
      ->check(CLI::Range(1.0, 7200.0));
  auto* song = cmd->add_option("--song", o->song, "Use this song instead of the repeated bundled one")->check(CLI::ExistingFile);
  add_lyrics_option(cmd, &o->lyrics)->needs(song);  // the repeated bundled song brings its own
  cmd->add_flag("--profile", o->profile,
                 "Also profile the generator op by op (libtorch's profiler): self times and the share of the sgemm peak");
  add_model_option(cmd, &o->model);
  add_output_option(cmd, &o->output, "JSON file with the figures (default: stdout)", false);
  registry.add(cmd, [o] { run_bench(*o); });
}

}  // namespace t2s::cli
