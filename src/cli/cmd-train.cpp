// think2sing train: the Think2Sing generator (diffusion + Intensity2Motion) on a dataset.
#include "commands.h"
#include "options.h"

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
  registry.add(cmd, [o] { not_built("train"); });
}

}  // namespace t2s::cli
