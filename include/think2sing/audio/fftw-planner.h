#pragma once
// FFTW's planner (plan creation and destruction) is not thread-safe; executing plans is. Every
// planner call in the process -- ours and those aubio makes inside new_aubio_pitch /
// del_aubio_pitch -- holds this mutex, so several analyses may run at once (dataset build).
#include <mutex>

namespace t2s {

std::mutex& fftw_planner_mutex();

}  // namespace t2s
