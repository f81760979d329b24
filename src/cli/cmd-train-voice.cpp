// think2sing train-voice: the singing-voice detector (audio/voice-detector.h) trained on mixes
// made here (train/voice-mixes.h).
#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/core/log.h"
#include "think2sing/train/voice-detector-training.h"

namespace t2s::cli {
namespace {

struct TrainVoiceOptions {
  VoiceTrainOptions train;
  std::string corpus, output, soundfont;
  std::vector<std::string> voices, stems, instrumentals;
};

void run_train_voice(TrainVoiceOptions& o) {
  o.train.corpus = o.corpus;
  o.train.output = o.output;
  o.train.soundfont = o.soundfont;
  for (const auto& v : o.voices) o.train.voices.emplace_back(v);
  for (const auto& v : o.stems) o.train.stems.emplace_back(v);
  for (const auto& b : o.instrumentals) o.train.instrumentals.emplace_back(b);
  o.train.threads = worker_threads();
  ProgressBar bar("train-voice", "steps");
  const VoiceTrainReport r = train_voice_detector(o.train, bar.progress());
  bar.finish();
  log_info("voice detector {} ({} parameters) in {:.0f} s: loss {:.4f}, validation {:.4f}; held-out corpus songs ({}): "
           "macro F {:.3f} (vocal activity {:.3f})",
           o.output, r.parameters, r.seconds, r.final_loss, r.validation_loss, r.held_out_songs, r.held_out_macro_f,
           r.baseline_macro_f);
}

}  // namespace

void add_train_voice_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<TrainVoiceOptions>();
  auto* cmd = root.add_subcommand("train-voice", "Train the singing-voice detector on mixes of voices over bands");
  cmd->add_option("--corpus", o->corpus, "A synthetic corpus (think2sing synth): its voices, bands and mixes")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--corpus-songs", o->train.corpus_songs, "Train-split corpus songs to read")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--voice", o->voices, "A real voice (audio with a JSON beside it holding \"voiced\" stretches); repeatable")
      ->check(CLI::ExistingFile);
  cmd->add_option("--stem", o->stems, "A real clean voice (a stem, a cappella), labelled by its own vocal activity; repeatable")
      ->check(CLI::ExistingFile);
  cmd->add_option("--instrumental", o->instrumentals, "A real instrumental (no voice); repeatable")->check(CLI::ExistingFile);
  cmd->add_option("--soundfont-bands", o->train.soundfont_bands, "Random instrumental pieces rendered through --soundfont")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  cmd->add_option("--soundfont", o->soundfont, "SoundFont for those pieces (default: the corpus' own)")->check(CLI::ExistingFile);
  cmd->add_option("--clips", o->train.clips, "Training mixes")->check(CLI::Range(2, 1000000))->capture_default_str();
  cmd->add_option("--clip-seconds", o->train.clip_seconds, "Length of one mix")->check(CLI::Range(1.0, 60.0))->capture_default_str();
  cmd->add_option("--steps", o->train.steps, "Optimiser steps")->check(CLI::Range(1, 10000000))->capture_default_str();
  cmd->add_option("--batch-size", o->train.batch_size, "Mixes per step")->check(CLI::Range(1, 4096))->capture_default_str();
  cmd->add_option("--lr", o->train.lr, "Adam learning rate (cosine decay to 0)")->check(CLI::Range(1e-6, 1.0))->capture_default_str();
  cmd->add_option("--channels", o->train.channels, "Width of the network")->check(CLI::Range(4, 512))->capture_default_str();
  add_seed_option(cmd, &o->train.seed);
  add_output_option(cmd, &o->output, "detector file (.npz)");
  registry.add(cmd, [o] { run_train_voice(*o); });
}

}  // namespace t2s::cli
