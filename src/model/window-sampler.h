#pragma once
// Sampling a song longer than one window, many windows at a time. Windows overlap only their
// neighbours (by at most half a window), so they fall into passes of windows that share no frame:
// the even windows, then the odd ones (a third pass only where the last window, shifted back to end
// at the last frame, reaches two windows back). Every window of a pass is sampled at once — in
// batches, the batches on several threads — from its own noise; a window of a later pass is
// inpainted on both sides from the frames the passes before it made (ddim_sample's soft hold), and
// the song is the windows cross-faded with raised-cosine ramps over the shared frames.
//
// Why not MultiDiffusion (averaging every window's x0 where windows overlap, at every step), which
// was built and measured first: on the shipped model it let an edit travel (0.057 beyond a window
// from the edited block, against <= 0.05) and drew the hand-written subtitles of the round trip less
// well (seed 0: 0.70 mean event F1, against 0.75 here and 0.77 one window after another; over seeds
// 0-4 these passes and one window after another are alike, 0.70 and 0.69). Here an edit reaches only
// the windows of the other parity beside the edited ones, and every window is a sample of the model
// rather than an average of several.
// Internal header (includes torch).
#include <torch/torch.h>

#include <functional>
#include <vector>

#include "think2sing-net.h"
#include "think2sing/core/progress.h"

namespace t2s::model {

// The windows of a T-frame sequence (window_starts of generator.h), their passes and cross-fade
// weights: each window's weight rises over the frames it shares with the window before and falls
// over those it shares with the one after (ramps that sum to 1 across a join, > 0 everywhere).
class WindowLayout {
 public:
  WindowLayout(int frames, int length, std::vector<int> starts);
  int frames() const { return frames_; }
  int length() const { return length_; }
  int windows() const { return static_cast<int>(starts_.size()); }
  const std::vector<int>& starts() const { return starts_; }
  // Window indices by pass: no two windows of a pass share a frame; each window is in the first
  // pass where it shares none.
  const std::vector<std::vector<int>>& passes() const { return passes_; }

  // The given windows of seq [T, C] -> [count, L, C]
  torch::Tensor gather(const torch::Tensor& seq, const std::vector<int>& windows) const;
  // sum [T, C] += the windows [count, L, C] (the given windows) times their weights;
  // weight_sum [T, 1] += those weights
  void accumulate(torch::Tensor& sum, torch::Tensor& weight_sum, const torch::Tensor& values,
                  const std::vector<int>& windows) const;
  // The windows' values [W, L, C] cross-faded into one sequence [T, C]
  torch::Tensor cross_fade(const torch::Tensor& values) const;
  // Hold weights [count, L, 1] of the given windows on the frames where covered [T] (bool) is true:
  // 1 at the window's edge, falling to 0 over the covered span at either end (raised cosine).
  torch::Tensor hold_weights(const torch::Tensor& covered, const std::vector<int>& windows) const;

 private:
  int frames_, length_;
  std::vector<int> starts_;
  std::vector<std::vector<int>> passes_;
  torch::Tensor weights_;  // [W, L, 1]
};

// The windows per batch when `count` windows are sampled at once, at most `max_batch` a batch: the
// batches as even as can be and, from two windows on, an even number of them (two workers share
// them evenly). It depends on the count alone, never on the threads, so the output does not either.
int batch_size(int count, int max_batch);
// `windows` cut into consecutive batches of batch_size(windows.size(), max_batch).
std::vector<std::vector<int>> split_batches(const std::vector<int>& windows, int max_batch);

// task(k) for k in [0, count) on up to `workers` threads (core/parallel.h), without autograd, each
// thread's libtorch ops on a share of the caller's intra-op threads (one each when every worker is
// busy): two threads on two batches of windows scale where two intra-op threads on one small
// matrix product do not (docs/MODEL.md, speed). The caller's thread count is restored afterwards.
void parallel_batches(int count, int workers, const std::function<void(int k)>& task);

// The prepared conditions (prepare_guided) of the given windows, in that order.
using PrepareWindows = std::function<GuidedConditions(const std::vector<int>& windows)>;

// Samples every window of `layout` (above) from its rows of noise [T, X]: DDIM with `steps` steps,
// batches of at most `max_batch` windows on `workers` threads. Returns each window's x0 [W, L, X]
// (cross_fade() joins them); a window's x0 depends only on its own conditions and noise and, in a
// later pass, on the windows beside it. `progress` counts windows.
torch::Tensor sample_windows(Think2SingNet& net, const DiffusionSchedule& schedule, const WindowLayout& layout,
                             const PrepareWindows& prepare, const torch::Tensor& noise, int steps, int max_batch,
                             int workers, const Progress& progress = {});

}  // namespace t2s::model
