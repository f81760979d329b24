#pragma once
// Training of the Think2Sing generator (paper §Loss Functions, §Implementation Details): the
// diffusion denoiser (predicting x0) and Intensity2Motion, Adam, windows sampled from the train
// split, GT subtitles supervising the mappers, gradient-guided adaptive loss weights.
//
// Output directory:
//   checkpoint.t2s   the latest checkpoint (model/checkpoint-file.h), written atomically every N steps
//   metrics.jsonl    one JSON object per step (losses, adaptive weights) and per evaluation (heldout_x0)
//   loss.svg         the training and held-out loss curves
// Resuming (`resume`) continues bit-identically: the sampler and every random draw of step s are
// seeded from (seed, s) and the checkpoint holds weights, Adam state, loss weights and RNG state.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "think2sing/core/progress.h"
#include "think2sing/train/distributed.h"

namespace t2s {

struct TrainOptions {
  std::filesystem::path data_dir;
  std::filesystem::path output_dir;
  std::string preset = "small";
  std::string variant = "full";
  int steps = 2000;
  int batch_size = 64;
  double lr = 4e-4;
  // "constant" (the paper), or "cosine": from lr at step 0 down to lr_final x lr at step `steps`
  // (the horizon is this call's steps: resuming with more steps continues on the longer curve).
  std::string lr_schedule = "constant";
  double lr_final = 0.1;
  int window = 120;
  int checkpoint_every = 200;
  int log_every = 20;       // adaptive weights are recomputed every log_every steps
  int eval_every = 0;       // held-out x0 loss every N steps (0 = at checkpoints)
  int eval_windows = 32;
  bool resume = false;
  // A new run (step 0, a fresh optimizer) that starts from the weights of this checkpoint (of
  // `think2sing train`, or a released model): its configuration, normalisation and vocabulary are
  // kept, so it must be of the same variant. For fine-tuning; not with `resume`.
  std::filesystem::path init_from;
  // Arch-2 intensity models: the share of the Intensity2Motion terms taken through the denoiser's
  // own intensities (the semantic gradient, which trains the denoiser on the motion itself); the
  // rest through the GT intensities (which keeps Intensity2Motion right on them: the oracle).
  double own_intensity_share = 0.5;
  // Intensity models: the weight of the jaw's opening in the Intensity2Motion terms, against 1 for
  // each expression coefficient and the jaw's other two axes (the opening moves the lips most: LVE).
  double jaw_weight = 1.0;
  // Arch-2 intensity models: add this x the lips' squared error through the head model (the motion of
  // the denoiser's own intensities, linearised at the mean pose; relative to the GT lips' spread) to the
  // Intensity2Motion reconstruction term. 0 = none.
  double lip_weight = 0.0;
  std::uint64_t seed = 0;
  // "auto" (CUDA when this libtorch has it and a GPU is present), "cpu", "cuda[:N]". Batches are
  // built and every random tensor is drawn on the CPU, then moved: the draws do not depend on it.
  std::string device = "auto";
  // Pretrained TorchScript encoders replacing the built-in ones (frozen; a trainable Linear adapter
  // maps their width C to the model's). Their bytes are stored in the checkpoint.
  std::filesystem::path audio_encoder;  // [B, L, 84] float32 -> [B, L, C]
  std::filesystem::path text_encoder;   // [N, K] int64 token ids -> [N, C]
  // Data-parallel workers (train/distributed.h): batch_size is per worker, the global batch is
  // world_size x batch_size. Step s draws the global batch's windows and random tensors from
  // (seed, s) and every rank takes its rows, so one process is the plain trainer and N workers
  // with batch B follow one worker with batch N x B (up to floating-point rounding). Gradients,
  // the adaptive weights' gradient norms and the logged losses are averaged over the workers;
  // rank 0 alone writes the outputs and reports progress.
  DistributedEnv distributed;
};

struct TrainResult {
  std::int64_t parameters = 0;
  int first_step = 0;  // 0, or the checkpoint's step when resumed
  int last_step = 0;
  std::vector<std::pair<int, double>> heldout;  // (step, held-out x0 MSE), step 0 = before training; rank 0 only
  std::vector<double> losses;                    // total loss of every step run in this call
  double seconds = 0.0;
};

// The learning rate of step `step` (0-based) under the options' schedule; UserError for an unknown one.
double learning_rate(const TrainOptions& options, int step);

// Trains; progress(step, steps, "loss ..."). Throws UserError for a bad dataset, a checkpoint that
// does not match the options, or a wrong/corrupt checkpoint file. Not thread-safe (libtorch global RNG).
TrainResult train_generator(const TrainOptions& options, const Progress& progress = {});

// Path of the checkpoint in a run directory.
std::filesystem::path checkpoint_path(const std::filesystem::path& run_dir);

}  // namespace t2s
