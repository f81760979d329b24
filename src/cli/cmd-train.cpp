// think2sing train: the Think2Sing generator (diffusion + Intensity2Motion) on a dataset.
#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/train/trainer.h"

namespace t2s::cli {
namespace {
struct TrainOptions {
  std::string data;
  std::string preset = "small";
  std::string variant = "full";
  int steps = 2000;
  int batch_size = 64;
  double lr = 4e-4;
  int window = 120;
  int checkpoint_every = 200;
  int log_every = 20;
  int nproc = 1;
  bool resume = false;
  std::string audio_encoder;
  std::string text_encoder;
  std::string output;
  int eval_windows = 32;
  std::uint64_t seed = 0;
};
}  // namespace

void add_train_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<TrainOptions>();
  auto* cmd = root.add_subcommand("train", "Train the generator; distributed with torchrun's environment (MASTER_ADDR, RANK, ...)");
  cmd->add_option("data", o->data, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--preset", o->preset, "Model size: small (<= 8 M parameters, CPU) or paper (~22 M)")
      ->check(CLI::IsMember({"small", "paper"}));
  cmd->add_option("--variant", o->variant, "Ablation variant")->check(CLI::IsMember({"full", "direct-flame", "lyrics-sub", "no-sub"}));
  cmd->add_option("--train-steps", o->steps, "Optimiser steps")->check(CLI::Range(1, 100000000));
  cmd->add_option("--batch-size", o->batch_size, "Windows per step and worker (paper: 64)")->check(CLI::Range(1, 4096));
  cmd->add_option("--lr", o->lr, "Adam learning rate (paper: 4e-4)")->check(CLI::Range(1e-7, 1.0));
  cmd->add_option("--window", o->window, "Training window length in frames")->check(CLI::Range(8, 4096));
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "Write a checkpoint every N steps")->check(CLI::Range(1, 100000000));
  cmd->add_option("--log-every", o->log_every, "Log losses and adaptive weights every N steps")->check(CLI::Range(1, 100000000));
  cmd->add_option("--nproc", o->nproc, "Spawn N local data-parallel workers (Gloo)")->check(CLI::Range(1, 256));
  cmd->add_flag("--resume", o->resume, "Continue bit-identically from the last checkpoint in the output directory");
  cmd->add_option("--audio-encoder", o->audio_encoder, "Pretrained TorchScript audio encoder (default: trained with the model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--text-encoder", o->text_encoder, "Pretrained TorchScript subtitle text encoder (default: trained with the model)")
      ->check(CLI::ExistingFile);
  add_seed_option(cmd, &o->seed);
  add_output_option(cmd, &o->output, "run directory (checkpoints, metrics.jsonl, loss plot)");
  cmd->add_option("--eval-windows", o->eval_windows, "Held-out windows of the test split for the x0 loss")
      ->check(CLI::Range(1, 100000));
  registry.add(cmd, [o] {
    if (o->nproc != 1) throw UserError("--nproc: distributed data-parallel training is not built yet (issue 7)");
    if (!o->audio_encoder.empty() || !o->text_encoder.empty())
      throw UserError("--audio-encoder/--text-encoder: TorchScript encoders are not supported yet (issue 7)");
    t2s::TrainOptions t;
    t.data_dir = o->data;
    t.output_dir = o->output;
    t.preset = o->preset;
    t.variant = o->variant;
    t.steps = o->steps;
    t.batch_size = o->batch_size;
    t.lr = o->lr;
    t.window = o->window;
    t.checkpoint_every = o->checkpoint_every;
    t.log_every = o->log_every;
    t.eval_windows = o->eval_windows;
    t.resume = o->resume;
    t.seed = o->seed;
    ProgressBar bar("train", "steps");
    TrainResult r = train_generator(t, bar.progress());
    bar.finish();
    log_info("{} parameters, steps {}..{} in {:.1f} s", r.parameters, r.first_step, r.last_step, r.seconds);
    if (r.heldout.size() >= 2)
      log_info("held-out x0 loss {:.4f} (step {}) -> {:.4f} (step {})", r.heldout.front().second, r.heldout.front().first,
               r.heldout.back().second, r.heldout.back().first);
    log_info("checkpoint: {}", checkpoint_path(t.output_dir).string());
  });
}

}  // namespace t2s::cli
