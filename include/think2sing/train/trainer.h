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

namespace t2s {

struct TrainOptions {
  std::filesystem::path data_dir;
  std::filesystem::path output_dir;
  std::string preset = "small";
  std::string variant = "full";
  int steps = 2000;
  int batch_size = 64;
  double lr = 4e-4;
  int window = 120;
  int checkpoint_every = 200;
  int log_every = 20;       // adaptive weights are recomputed every log_every steps
  int eval_every = 0;       // held-out x0 loss every N steps (0 = at checkpoints)
  int eval_windows = 32;
  bool resume = false;
  std::uint64_t seed = 0;
};

struct TrainResult {
  std::int64_t parameters = 0;
  int first_step = 0;  // 0, or the checkpoint's step when resumed
  int last_step = 0;
  std::vector<std::pair<int, double>> heldout;  // (step, held-out x0 MSE), step 0 = before training
  std::vector<double> losses;                    // total loss of every step run in this call
  double seconds = 0.0;
};

// Trains; progress(step, steps, "loss ..."). Throws UserError for a bad dataset, a checkpoint that
// does not match the options, or a wrong/corrupt checkpoint file. Not thread-safe (libtorch global RNG).
TrainResult train_generator(const TrainOptions& options, const Progress& progress = {});

// Path of the checkpoint in a run directory.
std::filesystem::path checkpoint_path(const std::filesystem::path& run_dir);

}  // namespace t2s
