#pragma once
// `think2sing dataset import --format F SRC -o corpus/`: real data into the corpus layout that
// `dataset build` reads (one folder per clip: audio, motion.npz, optional lyrics and meta.json).
//
// SRC holds one sub-folder per clip, each with an audio file (audio.* / vocal.* / any .wav,
// .flac, .mp3, .ogg), optional lyrics (*.lrc, *.srt, *.txt) and the motion in format F:
//   emoca         per-frame folders (sorted by name), each with exp.npy [50], pose.npy [6] =
//                 global(3) + jaw(3), optional shape.npy
//   diffposetalk  one .npz with exp [T, 50], pose [T, 6] = global(3) + jaw(3), optional shape
//   smplx         one .npz with expressions [T, E] and poses [T, 165]: global 0:3, neck 36:39,
//                 head 45:48, jaw 66:69 (neck_pose = neck composed with head); fps from
//                 mocap_frame_rate / mocap_framerate when present
//   generic       motion.npz already in think2sing's format (copied after validation)
// Imported FLAME motion gets head_model "flame"; annotate it with `dataset build --head flame:PATH`.
#include <filesystem>
#include <string>
#include <vector>

namespace t2s {

struct ImportOptions {
  std::string format;  // emoca | diffposetalk | smplx | generic
  std::filesystem::path source;
  std::filesystem::path output;
  double fps = 30.0;   // when the source does not say
};

struct ImportSummary {
  int imported = 0;
  std::vector<std::string> failed;  // "clip: reason"
};

ImportSummary import_corpus(const ImportOptions& options);

}  // namespace t2s
