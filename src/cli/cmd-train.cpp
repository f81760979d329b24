// think2sing train: the Think2Sing generator (diffusion + Intensity2Motion) on a dataset; data-parallel
// over local workers (--nproc) or torchrun's environment (train/distributed.h).
#include <algorithm>

#include "commands.h"
#include "options.h"
#include "progress-bar.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/model/generator.h"
#include "think2sing/train/distributed.h"
#include "think2sing/train/trainer.h"

namespace t2s::cli {
namespace {
// The trainer's own options (defaults in train/trainer.h) plus what only the command line has.
struct TrainCommand {
  t2s::TrainOptions train;
  std::string data;
  std::string output;
  std::string release;
  int nproc = 1;
  std::string audio_encoder;
  std::string text_encoder;
};

// --nproc N: N local workers of this very command line; returns when all have succeeded, throws
// with the failing worker's status (2: UserError, else InternalError) otherwise.
void run_local_workers(int nproc) {
  const int threads = std::max(1, worker_threads() / nproc);
  std::vector<std::string> args = process_arguments();
  if (!args.empty()) args.erase(args.begin());
  LocalLaunch launch;
  launch.executable = std::filesystem::read_symlink("/proc/self/exe");
  launch.arguments = worker_arguments(args, threads);
  launch.workers = nproc;
  log_info("{} data-parallel workers, {} thread(s) each (c10d via 127.0.0.1)", nproc, threads);
  int failed = -1;
  const int status = launch_local_workers(launch, &failed);
  if (status == 0) return;
  const std::string what = fmt::format("worker {} of {} failed (exit status {})", failed, nproc, status);
  if (status == kExitUserError) throw UserError(what);
  throw InternalError(what);
}
}  // namespace

void add_train_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<TrainCommand>();
  t2s::TrainOptions& t = o->train;
  auto* cmd = root.add_subcommand("train", "Train the generator; distributed with torchrun's environment (MASTER_ADDR, RANK, ...)");
  cmd->add_option("data", o->data, "Dataset directory")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--preset", t.preset, "Model size: small (<= 8 M parameters, CPU) or paper (~22 M)")
      ->check(CLI::IsMember({"small", "paper"}));
  cmd->add_option("--variant", t.variant, "Ablation variant")->check(CLI::IsMember({"full", "direct-flame", "lyrics-sub", "no-sub", "regression"}));
  cmd->add_option("--train-steps", t.steps, "Optimiser steps")->check(CLI::Range(1, 100000000));
  cmd->add_option("--batch-size", t.batch_size, "Windows per step and worker (paper: 64)")->check(CLI::Range(1, 4096));
  cmd->add_option("--lr", t.lr, "Adam learning rate (paper: 4e-4)")->check(CLI::Range(1e-7, 1.0));
  cmd->add_option("--lr-schedule", t.lr_schedule, "constant (paper), or cosine: down to --lr-final x --lr at the last step")
      ->check(CLI::IsMember({"constant", "cosine"}));
  cmd->add_option("--lr-final", t.lr_final, "The cosine schedule's last rate, as a fraction of --lr")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--window", t.window, "Training window length in frames")->check(CLI::Range(8, 4096));
  cmd->add_option("--checkpoint-every", t.checkpoint_every, "Write a checkpoint every N steps")->check(CLI::Range(1, 100000000));
  cmd->add_option("--log-every", t.log_every, "Log losses and adaptive weights every N steps")->check(CLI::Range(1, 100000000));
  cmd->add_option("--nproc", o->nproc,
                  "Spawn N local data-parallel workers (Gloo; --batch-size is per worker, --threads is shared among them)")
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--resume", t.resume, "Continue bit-identically from the last checkpoint in the output directory");
  cmd->add_option("--init-from", t.init_from,
                  "Start a new run from this checkpoint's or model's weights (same preset and variant; fine-tuning)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--own-intensity-share", t.own_intensity_share,
                  "Share of the Intensity2Motion loss taken through the denoiser's own intensities (the rest through GT's)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--jaw-weight", t.jaw_weight,
                  "Weight of the jaw opening in the Intensity2Motion loss (1 = like each expression coefficient)")
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--lip-weight", t.lip_weight,
                  "Weight of the lips' error through the head model in the Intensity2Motion loss (0 = none)")
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--audio-encoder", o->audio_encoder,
                  "Pretrained TorchScript audio encoder, frozen: [B, L, 84] -> [B, L, C] (default: trained with the model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--text-encoder", o->text_encoder,
                  "Pretrained TorchScript subtitle text encoder, frozen: token ids [N, K] -> [N, C] (default: trained with the model)")
      ->check(CLI::ExistingFile);
  add_device_option(cmd, &t.device);
  add_seed_option(cmd, &t.seed);
  add_output_option(cmd, &o->output, "run directory (checkpoints, metrics.jsonl, loss plot)");
  cmd->add_option("--eval-windows", t.eval_windows, "Held-out windows of the test split for the x0 loss")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--release", o->release,
                  "At the end, also write an inference-only model file (no optimizer state) here, e.g. models/NAME.t2s");
  registry.add(cmd, [o] {
    t2s::TrainOptions t = o->train;
    t.data_dir = o->data;
    t.output_dir = o->output;
    t.audio_encoder = o->audio_encoder;
    t.text_encoder = o->text_encoder;
    t.distributed = distributed_env();
    if (o->nproc > 1) {
      if (t.distributed.distributed())
        throw UserError("--nproc " + std::to_string(o->nproc) + " under torchrun's environment (WORLD_SIZE=" +
                        std::to_string(t.distributed.world_size) + "): use one or the other");
      run_local_workers(o->nproc);
      return;
    }
    if (t.distributed.rank != 0) {  // workers other than rank 0 train silently
      train_generator(t);
      return;
    }
    ProgressBar bar("train", "steps");
    TrainResult r = train_generator(t, bar.progress());
    bar.finish();
    log_info("{} parameters, steps {}..{} in {:.1f} s", r.parameters, r.first_step, r.last_step, r.seconds);
    if (r.heldout.size() >= 2)
      log_info("held-out x0 loss {:.4f} (step {}) -> {:.4f} (step {})", r.heldout.front().second, r.heldout.front().first,
               r.heldout.back().second, r.heldout.back().first);
    log_info("checkpoint: {}", checkpoint_path(t.output_dir).string());
    if (!o->release.empty()) {
      Generator::load(checkpoint_path(t.output_dir)).save_release(o->release);
      log_info("released model: {}", o->release);
    }
  });
}

}  // namespace t2s::cli
