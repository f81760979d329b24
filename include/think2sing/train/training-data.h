#pragma once
// The training side of a dataset (data/ of `think2sing dataset build`): every clip of a split in
// memory, the normalisation statistics of the train split, and the deterministic window sampler.
// Torch-free.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "think2sing/model/model-config.h"
#include "think2sing/model/model-inputs.h"

namespace t2s {

struct TrainingClip {
  std::string name;
  double fps = 30.0;
  std::size_t frames = 0;
  std::vector<float> audio;       // [T * 90] audio_channels() with the record's beats, unnormalised
  std::vector<float> amplitude;   // [T * 42] dL of the intensity proxy (metres)
  std::vector<float> displacement;  // [T * 84] signed displacements of the arch-2 proxy (metres); empty
                                    // for a dataset built before it existed
  std::vector<float> neck;        // [T * 3]
  std::vector<float> motion;      // [T * (E + 3)] expression then jaw
  std::size_t num_expressions = 0;
  std::vector<std::string> expression_names;
  std::string head_model;
  std::vector<MotionSubtitle> subtitles;  // the GT subtitles, or the lyric lines (lyrics-sub), or none (no-sub)
};

struct ClipRecord;

// The lyrics-sub variant's conditioning, in training and at evaluation: every region's subtitle is
// the lyric line, over the line's interval.
std::vector<MotionSubtitle> lyric_line_subtitles(const ClipRecord& record);

// Loads the clips of `split` ("train" / "test"); the subtitles follow `variant`. Frame counts of the
// clip's files are cut to the shortest. Throws InputError for missing/inconsistent files.
std::vector<TrainingClip> load_training_clips(const std::filesystem::path& data_dir, const std::string& split,
                                              ModelVariant variant);

// Per-channel mean/std over every frame of `clips` (std floored at 1e-3), the mean window
// min/max of dL over windows of `window` frames and, when every clip has them, the fixed scale of the
// signed displacements (signed_intensity_scale: the 99th percentile of |d| per channel) and neck_p99.
NormStats compute_norm_stats(const std::vector<TrainingClip>& clips, int window);
// The 99th percentile of |neck pose| per axis over every frame of `clips`, radians (the generator's soft
// neck limit; floored at 1e-3); empty when there are no frames.
std::vector<float> neck_p99(const std::vector<TrainingClip>& clips);

struct WindowRef {
  int clip = 0;
  int start = 0;
};

// `count` windows of `window` frames, uniformly over clips with at least `window` frames and their
// start frames; a pure function of (seed, step) so that --resume samples the same windows.
// Throws UserError when no clip is long enough.
std::vector<WindowRef> sample_windows(const std::vector<TrainingClip>& clips, int window, int count,
                                      std::uint64_t seed, std::int64_t step);

// Fixed evaluation windows: consecutive non-overlapping windows of each clip, round-robin over clips,
// at most `max_windows`.
std::vector<WindowRef> evaluation_windows(const std::vector<TrainingClip>& clips, int window, int max_windows);

// A dataset clip's intensity proxy: dL [T * 42] (metres) of its intensity.npz. InputError when the
// file or its 'amplitude' [T, 42] array is missing or malformed.
std::vector<float> read_clip_amplitude(const std::filesystem::path& clip_dir);
// The signed displacements [T * 84] (metres) of its intensity.npz; empty when the file has no
// 'displacement' array (built before the arch-2 proxy), InputError when it is malformed.
std::vector<float> read_clip_displacement(const std::filesystem::path& clip_dir);
// The proxy an arch-`arch` Intensity2Motion reads: amplitudes (1) or displacements (2; InputError when
// the dataset predates them: rebuild it with `dataset build`).
std::vector<float> read_clip_proxy(const std::filesystem::path& clip_dir, int arch);

// Normalised intensity of frames [s, s + L) (I = 2 (dL - min) / (max - min) - 1, 0 when max == min):
// values [L * 42] and the window's min/max [42] each.
void window_intensity(const TrainingClip& clip, int s, int L, float* values, float* min, float* max);
// The arch-2 intensities of frames [s, s + L): I = d / scale, values [L * 84].
void window_signed_intensity(const TrainingClip& clip, int s, int L, const std::vector<float>& scale, float* values);

// splitmix64 of (seed, step): seeds of the per-step generators.
std::uint64_t step_seed(std::uint64_t seed, std::int64_t step);

}  // namespace t2s
