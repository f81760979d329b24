#pragma once
// Inference with a trained checkpoint (paper Fig. overview, right half): frame features + motion
// subtitles -> DDIM sampling of x0 = [neck, intensities] -> Intensity2Motion -> motion for the head
// model the checkpoint was trained on. Torch-free header (pimpl).
//
// Windowed generation: the song is cut into consecutive windows of the training window length
// (the last one shifted back to end at the last frame, the frames it repeats taken from it); every
// window is sampled independently with noise seeded from (seed, window index). Generated
// intensities are denormalised with the train split's mean window min/max (the GT range is unknown
// at inference). Not thread-safe per object (libtorch modules); use one Generator per thread.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "think2sing/audio/frame-features.h"
#include "think2sing/model/model-config.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {

struct GenerateOptions {
  std::uint64_t seed = 0;
  double guidance = 1.0;  // classifier-free guidance w (1 = conditional only)
  int steps = 20;         // DDIM steps
};

class Generator {
 public:
  // Reads a checkpoint of `think2sing train` (InputError for a wrong/corrupt file).
  static Generator load(const std::filesystem::path& checkpoint);

  // Motion at the features' frame rate (frames = features.frames()); the head model is the
  // checkpoint's (head_model() / expression names). Subtitles are in seconds.
  MotionSequence generate(const FrameFeatures& features, const std::vector<MotionSubtitle>& subtitles,
                          const GenerateOptions& options) const;

  const ModelConfig& config() const;
  const std::string& head_model() const;
  int window() const;           // frames per generated window (the training window)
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
