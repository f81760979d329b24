#include "think2sing/runtime/op-profile.h"

#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <map>

namespace t2s {
namespace {

namespace prof = torch::autograd::profiler;

// 2 M N K of a matrix product from its input shapes (0 for any other op).
double gemm_gflop(const std::string& name, const std::vector<std::vector<int64_t>>& shapes) {
  auto flop = [](int64_t b, int64_t m, int64_t k, int64_t n) { return 2.0 * b * m * k * n / 1e9; };
  if (name == "aten::mm" && shapes.size() >= 2 && shapes[0].size() == 2 && shapes[1].size() == 2)
    return flop(1, shapes[0][0], shapes[0][1], shapes[1][1]);
  if (name == "aten::addmm" && shapes.size() >= 3 && shapes[1].size() == 2 && shapes[2].size() == 2)
    return flop(1, shapes[1][0], shapes[1][1], shapes[2][1]);
  if (name == "aten::bmm" && shapes.size() >= 2 && shapes[0].size() == 3 && shapes[1].size() == 3)
    return flop(shapes[0][0], shapes[0][1], shapes[0][2], shapes[1][2]);
  if (name == "aten::baddbmm" && shapes.size() >= 3 && shapes[1].size() == 3 && shapes[2].size() == 3)
    return flop(shapes[1][0], shapes[1][1], shapes[1][2], shapes[2][2]);
  return 0.0;
}

bool is_gemm(const std::string& name) {
  return name == "aten::mm" || name == "aten::addmm" || name == "aten::bmm" || name == "aten::baddbmm";
}

}  // namespace

OpProfile profile_ops(const std::function<void()>& fn) {
  prof::enableProfilerLegacy(prof::ProfilerConfig(prof::ProfilerState::CPU, /*report_input_shapes=*/true));
  const auto t0 = std::chrono::steady_clock::now();
  try {
    fn();
  } catch (...) {
    prof::disableProfilerLegacy();
    throw;
  }
  OpProfile p;
  p.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const prof::thread_event_lists lists = prof::disableProfilerLegacy();
  std::map<std::string, OpTime> by_name;
  for (const auto& events : lists) {
    // Ranges nest on a thread: a pop closes the latest push; self = own time - the children's.
    struct Open {
      const prof::LegacyEvent* push;
      double children_us;
    };
    std::vector<Open> stack;
    for (const auto& e : events) {
      if (e.kind() == prof::EventKind::PushRange) {
        stack.push_back({&e, 0.0});
      } else if (e.kind() == prof::EventKind::PopRange && !stack.empty()) {
        const Open open = stack.back();
        stack.pop_back();
        const double us = open.push->cpuElapsedUs(e);
        if (!stack.empty()) stack.back().children_us += us;
        const std::string name = open.push->name();
        OpTime& op = by_name[name];
        op.name = name;
        op.self_ms += std::max(0.0, us - open.children_us) / 1000.0;
        op.calls += 1;
        op.gflop += gemm_gflop(name, open.push->shapes());
      }
    }
  }
  for (auto& [name, op] : by_name) {
    p.self_ms += op.self_ms;
    if (is_gemm(name)) {
      p.gemm_ms += op.self_ms;
      p.gemm_gflop += op.gflop;
    }
    p.ops.push_back(op);
  }
  std::sort(p.ops.begin(), p.ops.end(), [](const OpTime& a, const OpTime& b) { return a.self_ms > b.self_ms; });
  return p;
}

}  // namespace t2s
