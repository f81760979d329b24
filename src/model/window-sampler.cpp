#include "window-sampler.h"

#include <cmath>

#include "think2sing/core/error.h"
#include "think2sing/core/parallel.h"
#include "think2sing/runtime/build-info.h"

namespace t2s::model {

WindowLayout::WindowLayout(int frames, int length, std::vector<int> starts)
    : frames_(frames), length_(length), starts_(std::move(starts)) {
  const int W = windows(), L = length_;
  if (W == 0 || L < 1 || starts_.front() != 0 || starts_.back() + L != frames_)
    throw InternalError("WindowLayout: the windows do not cover the sequence");
  weights_ = torch::ones({W, L, 1});
  auto wa = weights_.accessor<float, 3>();
  for (int w = 0; w < W; ++w) {
    const int before = w == 0 ? 0 : starts_[w - 1] + L - starts_[w];     // frames shared with window w - 1
    const int after = w + 1 == W ? 0 : starts_[w] + L - starts_[w + 1];  // ... with window w + 1
    if (before < 0 || after < 0) throw InternalError("WindowLayout: a gap between windows");
    for (int i = 0; i < before; ++i) wa[w][i][0] *= static_cast<float>((1.0 - std::cos(M_PI * (i + 1) / (before + 1))) / 2.0);
    for (int j = 0; j < after; ++j)
      wa[w][L - after + j][0] *= static_cast<float>((1.0 + std::cos(M_PI * (j + 1) / (after + 1))) / 2.0);
    // the first pass whose windows share no frame with this one
    std::size_t p = 0;
    for (;; ++p) {
      if (p == passes_.size()) passes_.emplace_back();
      bool shares = false;
      for (int o : passes_[p]) shares = shares || std::abs(starts_[o] - starts_[w]) < L;
      if (!shares) break;
    }
    passes_[p].push_back(w);
  }
}

torch::Tensor WindowLayout::gather(const torch::Tensor& seq, const std::vector<int>& windows) const {
  // seq: [T, C] -> [count, L, C]
  std::vector<torch::Tensor> views;
  views.reserve(windows.size());
  for (int w : windows) views.push_back(seq.narrow(0, starts_[static_cast<std::size_t>(w)], length_));
  return torch::stack(views);
}

void WindowLayout::accumulate(torch::Tensor& sum, torch::Tensor& weight_sum, const torch::Tensor& values,
                              const std::vector<int>& windows) const {
  // sum: [T, C], weight_sum: [T, 1], values: [count, L, C]
  const auto weights = weights_.to(values.device());
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const int w = windows[k], s = starts_[static_cast<std::size_t>(w)];
    sum.narrow(0, s, length_).add_(values[static_cast<int64_t>(k)] * weights[w]);
    weight_sum.narrow(0, s, length_).add_(weights[w]);
  }
}

torch::Tensor WindowLayout::hold_weights(const torch::Tensor& covered, const std::vector<int>& windows) const {
  // covered: [T] bool -> [count, L, 1]
  const int L = length_;
  auto hold = torch::zeros({static_cast<int64_t>(windows.size()), L, 1});
  const auto c = covered.cpu().contiguous();
  const bool* cp = c.data_ptr<bool>();
  auto ha = hold.accessor<float, 3>();
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const int s = starts_[static_cast<std::size_t>(windows[k])];
    int left = 0, right = 0;  // covered frames at the window's start and at its end
    while (left < L && cp[s + left]) ++left;
    while (right < L && cp[s + L - 1 - right]) ++right;
    for (int i = 0; i < left; ++i) ha[k][i][0] = static_cast<float>((1.0 + std::cos(M_PI * (i + 1) / (left + 1))) / 2.0);
    for (int j = 0; j < right; ++j) {
      const float m = static_cast<float>((1.0 - std::cos(M_PI * (j + 1) / (right + 1))) / 2.0);
      ha[k][L - right + j][0] = std::max(ha[k][L - right + j][0], m);
    }
  }
  return hold;
}

int batch_size(int count, int max_batch) {
  max_batch = std::max(1, max_batch);
  int n = (count + max_batch - 1) / max_batch;
  if (count >= 2) n = std::max(n, 2);
  if (n > 1 && n % 2 == 1 && n < count) ++n;
  return std::max(1, (count + n - 1) / std::max(1, n));
}

std::vector<std::vector<int>> split_batches(const std::vector<int>& windows, int max_batch) {
  const int n = static_cast<int>(windows.size()), batch = batch_size(n, max_batch);
  std::vector<std::vector<int>> batches;
  for (int first = 0; first < n; first += batch)
    batches.emplace_back(windows.begin() + first, windows.begin() + std::min(n, first + batch));
  return batches;
}

void parallel_batches(int count, int workers, const std::function<void(int k)>& task) {
  const RestoreComputeThreads restore;
  const int running = std::max(1, std::min(workers, count));
  const int share = std::max(1, restore.threads() / running);
  parallel_for(static_cast<std::size_t>(count), running, [&](std::size_t k, int) {
    torch::NoGradGuard no_grad;  // grad mode is per thread
    if (share != compute_threads()) set_compute_threads(share);
    task(static_cast<int>(k));
  });
}

torch::Tensor sample_windows(Think2SingNet& net, const DiffusionSchedule& schedule, const WindowLayout& layout,
                             const PrepareWindows& prepare, const torch::Tensor& noise, int steps, int max_batch,
                             int workers, const Progress& progress) {
  // noise: [T, X] -> x0: [W, L, X]
  torch::NoGradGuard no_grad;
  const int64_t T = layout.frames(), X = noise.size(1);
  auto sum = torch::zeros({T, X}, noise.options());
  auto weight_sum = torch::zeros({T, 1}, noise.options());
  auto out = torch::empty({layout.windows(), layout.length(), X}, noise.options());
  int done = 0;
  for (const std::vector<int>& pass : layout.passes()) {
    const auto batches = split_batches(pass, max_batch);
    // what the passes before made, and where
    const auto covered = weight_sum.squeeze(1) > 0;
    const auto known = sum / weight_sum.clamp_min(1e-12);
    std::vector<torch::Tensor> x0(batches.size());
    parallel_batches(static_cast<int>(batches.size()), workers, [&](int k) {
      const std::vector<int>& ws = batches[static_cast<std::size_t>(k)];
      const auto hold = done > 0 ? layout.hold_weights(covered, ws).to(noise.device()) : torch::Tensor();
      x0[static_cast<std::size_t>(k)] = ddim_sample(net, schedule, prepare(ws), layout.gather(noise, ws), steps,
                                                    hold.defined() ? layout.gather(known, ws) : torch::Tensor(), hold);
    });
    for (std::size_t k = 0; k < batches.size(); ++k) {  // in order: the sum does not depend on the threads
      layout.accumulate(sum, weight_sum, x0[k], batches[k]);
      for (std::size_t i = 0; i < batches[k].size(); ++i) out[batches[k][i]].copy_(x0[k][static_cast<int64_t>(i)]);
    }
    done += static_cast<int>(pass.size());
    progress(done, layout.windows(), "windows");
  }
  return out;
}

torch::Tensor WindowLayout::cross_fade(const torch::Tensor& values) const {
  // values: [W, L, C] -> [T, C]
  auto sum = torch::zeros({frames_, values.size(2)}, values.options());
  auto weight_sum = torch::zeros({frames_, 1}, values.options());
  std::vector<int> all(static_cast<std::size_t>(windows()));
  for (int w = 0; w < windows(); ++w) all[static_cast<std::size_t>(w)] = w;
  accumulate(sum, weight_sum, values, all);
  return sum / weight_sum;
}

}  // namespace t2s::model
