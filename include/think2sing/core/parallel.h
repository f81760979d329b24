#pragma once
// Independent tasks on a few worker threads: the one pattern behind every parallel stage (corpus
// synthesis, dataset build, annotation, head vertices, OBJ export, evaluation).
//
// parallel_for(count, workers, task) calls task(index, worker) once for every index in [0, count).
// Indices are handed out in increasing order from a shared counter, so a slow task never holds up
// the others. At most min(workers, count) threads run, worker ids are in [0, workers): a stage
// that needs scratch memory per thread sizes it by `workers`. The calling thread is worker 0, so a
// stage reports progress `if (worker == 0)`, from the thread that owns the progress sink. The first
// exception a task throws stops the hand-out (tasks already running finish) and is rethrown once
// every worker has stopped; the other threads are always joined before the call returns.
#include <cstddef>
#include <functional>

namespace t2s {

// `requested` if positive, otherwise the number of cores; at least 1.
int resolve_worker_count(int requested);

void parallel_for(std::size_t count, int workers, const std::function<void(std::size_t index, int worker)>& task);

}  // namespace t2s
