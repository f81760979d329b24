#pragma once
// `think2sing train-voice`: trains the singing-voice detector (audio/voice-detector.h) on mixes
// made from the synthetic corpus, annotated real voices and real instrumentals (voice-mixes.h),
// with libtorch (binary cross-entropy per hop, Adam, cosine learning-rate decay), and writes it
// as a detector file. Then it measures, with the exported file (so the figure is the shipped
// detector's), the voice/no-voice macro F on the corpus' held-out test songs, against the
// hand-made baseline (vocal activity, audio/vocal-activity.h) on the same hops.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "think2sing/core/progress.h"

namespace t2s {

struct VoiceTrainOptions {
  std::filesystem::path corpus;                    // a synthetic corpus (think2sing synth)
  int corpus_songs = 120;                          // train-split songs read from it
  std::vector<std::filesystem::path> voices;       // annotated real voices (voice-mixes.h)
  std::vector<std::filesystem::path> stems;        // clean real voices without annotation
  std::vector<std::filesystem::path> instrumentals;  // real instrumentals
  int soundfont_bands = 0;                         // random pieces rendered through `soundfont`
  std::filesystem::path soundfont;                 // empty: find_soundfont()
  std::filesystem::path output;                    // the detector file (.npz)
  int clips = 2400;                                // training mixes
  double clip_seconds = 8.0;
  int steps = 3000;
  int batch_size = 16;
  double lr = 2e-3;
  int channels = 64;
  std::uint64_t seed = 0;
  int threads = 2;
};

struct VoiceTrainReport {
  std::size_t parameters = 0;
  double final_loss = 0.0;        // mean training loss over the last tenth of the steps
  double validation_loss = 0.0;   // on held-back mixes (a twentieth of them)
  int held_out_songs = 0;
  double held_out_macro_f = 0.0;  // the detector's voice_spans on the corpus' test songs
  double baseline_macro_f = 0.0;  // vocal activity (the hand-made cue) on the same songs
  double seconds = 0.0;
};

VoiceTrainReport train_voice_detector(const VoiceTrainOptions& options, const Progress& progress = {});

}  // namespace t2s
