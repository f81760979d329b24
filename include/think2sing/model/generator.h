#pragma once
// Inference with a trained checkpoint (paper Fig. overview, right half): frame features + motion
// subtitles -> DDIM sampling of x0 = [neck, intensities] -> Intensity2Motion -> motion for the head
// model the checkpoint was trained on. Torch-free header (pimpl).
//
// Any length (paper: fixed 4 s windows): the song is cut into windows of the training length that
// overlap by `overlap` frames (default a quarter window; the last window is shifted back to end at
// the last frame). The windows that share no frame are sampled at once (model/window-sampler.h): the
// even windows from noise, then the odd ones inpainted on both sides from them (their shared frames
// held softly to the x0 already generated at every DDIM step), `window_batch` windows per denoiser
// pass and the batches on the --threads workers; the windows are cross-faded (raised cosine) over
// the shared frames, so there is no seam. Frame f's noise is seeded from (seed, the first window
// that holds f). Deterministic for a seed and thread count (thread counts differ in the last bits,
// ~1e-7); an edit changes the windows it touches and the windows beside them, nothing further.
// Memory is O(frames) plus a batch of activations per worker. Generated
// intensities are denormalised with the train split's mean window min/max (the GT range is unknown
// at inference) for arch-1 models; arch-2 intensities carry their magnitude (a fixed scale of the
// training split) and Intensity2Motion takes them alone. The neck pose is limited softly per
// axis to a little over the training corpus's p99 (neck_limits; captured heads rarely pass 15-20
// degrees). Not thread-safe per object (libtorch modules); use one Generator per thread.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "think2sing/audio/frame-features.h"
#include "think2sing/audio/vocal-activity.h"
#include "think2sing/core/progress.h"
#include "think2sing/model/model-config.h"
#include "think2sing/motion/articulation.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

// What generate() did after sampling (run.json's jaw_live): filled when GenerateOptions::report is set.
struct GenerateReport {
  bool jaw_stage = false;        // the jaw stage ran
  bool voice_features = false;   // ... with the voice's own features
  double voice_liveliness = 0.0; // JawVoicing::liveliness (semitones)
  double live_weight = 0.0;      // JawVoicing::live
  std::size_t phonemes = 0;      // the articulation layer's phones (0: audio-only mouth)
};

struct GenerateOptions {
  std::uint64_t seed = 0;
  double guidance = 1.5;  // classifier-free guidance w (1 = conditional only, half the cost)
  // Per-region guidance (Region order: eyebrows, eyes, mouth, neck); a negative entry uses `guidance`.
  // The defaults were chosen on a validation corpus (24 songs of `synth --seed 77`, not the test
  // songs; docs/MODEL.md): guidance overshoots the eyes' categories (a squint pushed to a close) and
  // the brows', and helps the mouth and the neck (neck 3: adherence 0.758 against 0.691 at 2 and 0.733
  // at 4); a touch on the upper face (brows 1.1, eyes 1.05) brings its dynamics nearer the captured
  // ones (FDD 43.9 -> 27.6) for 0.011 of the brows' adherence. `--guidance W` sets every region to W.
  // The studio raises the regions a user edited.
  std::array<double, 4> region_guidance = {1.1, 1.05, 1.5, 3.0};
  // The weight region `r` (Region order) is generated with.
  double region_weight(std::size_t r) const { return region_guidance[r] >= 0.0 ? region_guidance[r] : guidance; }
  int steps = 20;         // DDIM steps
  int overlap = -1;       // frames shared by consecutive windows; -1 = window / 4
  int window_batch = 16;  // windows per denoiser pass (activations: O(window_batch) windows at a time)
  int workers = 0;        // threads sampling batches of windows side by side; 0 = parallel_workers()
  // The jaw closes in the song's quiet frames and stays open through sung notes (motion/jaw-voicing.h);
  // false leaves the jaw as Intensity2Motion made it (`--free-jaw`).
  bool jaw_follows_voice = true;
  // The voice's own features on the song's frames (Analysis::voice_frames(): a stem or the vocal
  // estimate), for the jaw stage's live-voice gate; null = none (the stage as for a level voice).
  // Not owned: it must outlive generate().
  const FrameFeatures* voice = nullptr;
  // Under a band, where the singing-voice detector hears the voice (Analysis::voice_activity when
  // Analysis::accompanied): the jaw stage keeps the jaw shut before the first of these spans and
  // after the last (motion/jaw-voicing.h); null = not bounded.
  // Not owned: it must outlive generate().
  const std::vector<Phrase>* voice_spans = nullptr;
  // The song's beats (seconds, the mix's beat tracker: Analysis::beats): an arch-3 model reads
  // their phase (model/model-inputs.h); empty = no pulse (those channels zero). Earlier models ignore it.
  std::vector<double> beats = {};
  // The lyrics' timed phonemes and sung lines (motion/articulation.h): the mouth sings the words
  // over what Intensity2Motion and the jaw stage made; null = audio-only articulation. Not owned.
  const ArticulationInput* articulation = nullptr;
  GenerateReport* report = nullptr;  // not owned; filled by generate()
};

// Soft limit of the generated neck pose per axis: values pass unchanged up to `knee` and are
// compressed smoothly (tanh) beyond it, never past `limit` (radians, 0 < knee < limit).
double limit_neck_angle(double radians, double knee, double limit);
// The knee and limit of each neck axis for a model: knee at the training corpus's p99 of |angle|
// (NormStats::neck_p99), limit kNeckHeadroom times it and never past kNeckLimitDeg; checkpoints
// without neck_p99 get kNeckKneeDeg for every axis.
inline constexpr double kNeckHeadroom = 1.2;  // issue 18: the neck's p99 within 20 % of the corpus's
inline constexpr double kNeckKneeDeg = 18.0;
inline constexpr double kNeckLimitDeg = 25.0;
struct NeckLimit {
  double knee = 0.0, limit = 0.0;  // radians
};
std::array<NeckLimit, 3> neck_limits(const std::vector<float>& neck_p99);

// The per-window min/max of dL that an arch-1 Intensity2Motion is given with the intensities.
enum class IntensityRange {
  kWindow,     // each window's own (as in training; known only when the amplitudes are)
  kTrainMean,  // the train split's mean window min/max (what generate() uses)
};

// First frames of the generation windows of a `frames`-long song (see above). Exposed for tests
// and the seam statistic.
std::vector<int> window_starts(int frames, int window, int overlap);

class Generator {
 public:
  // Reads a checkpoint of `think2sing train` (InputError for a wrong/corrupt file). `device`:
  // "auto" (CUDA when this libtorch has it and a GPU is present, else the CPU), "cpu", "cuda[:N]"
  // (UserError when unavailable). Plugged TorchScript encoders come from the checkpoint itself.
  static Generator load(const std::filesystem::path& checkpoint, const std::string& device = "auto");

  // Motion at the features' frame rate (frames = features.frames()); the head model is the
  // checkpoint's (head_model() / expression names). Subtitles are in seconds.
  // `progress` counts windows.
  MotionSequence generate(const FrameFeatures& features, const std::vector<MotionSubtitle>& subtitles,
                          const GenerateOptions& options, const Progress& progress = {}) const;

  // The stages generate() runs after sampling, in place: the jaw stage (options.jaw_follows_voice,
  // with options.voice), the articulation layer (options.articulation), ARKit's range; fills
  // options.report. For a motion made another way (eval's oracle rows), so that it is scored as a
  // generated one is. `features` are what the model heard, on the motion's frames.
  void finish_motion(MotionSequence& motion, const FrameFeatures& features, const GenerateOptions& options) const;

  // Intensity2Motion alone (the oracle diagnostic of `eval --oracle`): the proxy of a dataset clip's
  // intensity.npz — arch 1: amplitudes dL [T * 42], arch 2: signed displacements [T * 84], metres
  // (proxy_dims() per frame) -> expression and jaw at `fps`, in the generation windows of generate()
  // with the same cross-fade; the neck pose is left at zero. `range` matters for arch 1 only (arch 2
  // has no window range). UserError for a variant without Intensity2Motion (direct-flame, regression).
  MotionSequence map_intensities(const std::vector<float>& proxy, double fps, IntensityRange range) const;
  // Values per frame of the proxy map_intensities() takes: 42 (arch 1) or 84 (arch 2).
  int proxy_dims() const;

  // Writes an inference-only copy (config, normalisation, vocabulary, weights; no optimizer or RNG
  // state, about a third of the training checkpoint) that load() reads. Atomic.
  void save_release(const std::filesystem::path& path) const;

  const ModelConfig& config() const;
  const std::string& head_model() const;
  int window() const;           // frames per generated window (the training window)
  int overlap(const GenerateOptions& options) const;  // options.overlap, or window() / 4 when < 0
  std::int64_t parameters() const;
  int trained_steps() const;

  ~Generator();
  Generator(Generator&&) noexcept;
  Generator& operator=(Generator&&) noexcept;

 private:
  struct Impl;
  explicit Generator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace t2s
