#pragma once
// The main job (`think2sing animate`, the studio's jobs): song (+ lyrics) -> analysis -> motion
// subtitles (AGRA + Sing-CoT, or the user's edited file) -> generator + Intensity2Motion -> motion
// on the model's head -> analysis.json, subtitles.srt, motion.npz, head.glb, livelink.csv,
// preview.mp4 and run.json in one output folder. Every file is written atomically (replaced only
// when complete); inputs and the model are checked before anything is written, and run.json comes
// last, so a run that fails midway leaves no partial file and no run.json of its own.
//
// Thread-safety: one job per thread (each loads its own Generator).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "think2sing/core/progress.h"
#include "think2sing/model/generator.h"
#include "think2sing/reasoning/llm-client.h"

namespace t2s {

struct AnimateRequest {
  std::filesystem::path audio;
  std::filesystem::path lyrics;      // optional: .lrc/.srt/.txt
  std::string language;              // the lyrics' ISO 639-1 code for their phonemes; empty = detected
  bool articulate = true;            // the mouth sings the lyrics' phonemes (motion/articulation.h); false = audio only
  std::filesystem::path vocals;      // optional: isolated vocal stem for the analysis
  bool separate_vocals = false;      // AnalysisOptions::separate_vocals
  std::filesystem::path subtitles;   // optional: edited motion subtitles; skips reasoning
  std::string model;                 // empty = the embedded default (model/model-bundle.h)
  std::filesystem::path index;       // empty = the model's own AGRA index
  std::optional<LlmConfig> llm;      // empty = the offline reasoner
  int rounds = 3;                    // Sing-CoT validation rounds
  GenerateOptions generate;
  std::string device = "auto";       // Generator::load's device: auto, cpu, cuda[:N]
  bool video = true;
  std::string head;                  // the head head.glb and the preview show; empty = the ICT head (head/display-head.h)
  std::filesystem::path avatar;      // optional: the user's glTF/VRM avatar, driven into avatar.glb (export/avatar.h)
  std::filesystem::path output_dir;
};

struct AnimateResult {
  std::vector<std::filesystem::path> files;  // written, in order
  nlohmann::json run;                        // the content of run.json
  double duration = 0.0;                     // seconds of audio
};

// The stages, in order, as named to `stage_progress` and in run.json's timings.
inline const std::vector<std::string> kAnimateStages = {"analyze", "subtitles", "generate", "export", "video"};

// `stage_progress(name)` is called when a stage starts and returns the progress sink for it
// (may be null: no reports). Throws UserError/InputError for bad inputs.
AnimateResult run_animate(const AnimateRequest& request,
                          const std::function<Progress(const std::string& stage)>& stage_progress = {});

}  // namespace t2s
