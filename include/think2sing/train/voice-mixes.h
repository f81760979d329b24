#pragma once
// The singing-voice detector's training material: voices with exact per-hop labels and bands
// without a voice, and the mixes made from them (voice-detector-training.h trains on these).
//
// - The synthetic corpus (synth/corpus.h): each song's vocal stem is its voice, labelled by vocal
//   activity on the clean stem; its band is recovered from the mix (the mix's voice is the stem in
//   the corpus' room, so band = mix - s x that voice, s fitted by least squares: the band and the
//   voice are uncorrelated). Its original mix is also kept, for crops as the corpus made them and
//   for the held-out figure (the corpus' test split).
// - Annotated real voices: an audio file with a JSON beside it whose "voiced" holds [start, end]
//   stretches (the tests/data/real format).
// - Real instrumentals: an audio file that is all band (label 0 throughout); and random pieces
//   rendered through a sampled SoundFont, drawn with them.
// A mix: a voice crop in a room of random size over a band crop at a random level (-8 to +12 dB,
// voice over band) — the band sometimes doubled by a second one, in a room of its own, always
// with random shelves — then a noise floor half of the time, a random low and high shelf (+-6 dB)
// and a random overall level; some crops
// are band only, voice only, or a corpus song's own mix; 15 % of the voiced mixes take a real
// voice when there is one, and 45 % of the bands a real instrumental or a SoundFont piece.
// Not thread-safe per object; make_voice_clips runs its own workers.
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "think2sing/core/progress.h"

namespace t2s {

struct VoiceTrack {
  std::string name;
  std::vector<float> audio;      // 16 kHz mono
  std::vector<std::uint8_t> sung;  // per 10 ms hop: 1 where the voice sings (empty for a band)
};

struct VoiceMaterial {
  std::vector<VoiceTrack> voices;     // clean voices, labelled
  std::vector<VoiceTrack> bands;      // no voice
  std::vector<VoiceTrack> mixes;      // the corpus' own train-split mixes, labelled
  std::vector<VoiceTrack> held_out;   // the corpus' test-split mixes, labelled (never trained on)
  std::size_t real_bands = 0;         // bands[0, real_bands): real instrumentals and soundfont pieces
  std::size_t real_voices = 0;        // voices[0, real_voices) are real voices (and their shifted copies)
};

// Reads up to `max_songs` songs of a synthetic corpus (in name order; test-split songs go to
// held_out and do not count). InputError for a song folder without vocal.wav/mix.wav/meta.json.
void add_corpus_material(VoiceMaterial& material, const std::filesystem::path& corpus, int max_songs, int threads,
                         const Progress& progress = {});
// A real voice: `audio` plus its annotation (the same name, .json) with "voiced" stretches. Real
// voices are few, so each also comes pitch-shifted by -4, -2, +2 and +4 semitones (formants moved a
// third as far), as more singers.
void add_annotated_voice(VoiceMaterial& material, const std::filesystem::path& audio);
// A real voice without annotation: a clean recording (a stem, a cappella), labelled by its own vocal
// activity (audio/vocal-activity.h); shifted copies as above.
void add_clean_voice(VoiceMaterial& material, const std::filesystem::path& audio);
// A real instrumental (all of it band).
void add_instrumental(VoiceMaterial& material, const std::filesystem::path& audio);
// `count` random instrumental pieces (synth/instrumental-piece.h) of `seconds` each, rendered
// through `soundfont` (a sampled one, such as FluidR3_GM, sounds more like real instruments than the
// corpus' small one); they join the bands drawn with the real instrumentals' share.
void add_soundfont_bands(VoiceMaterial& material, int count, double seconds, const std::filesystem::path& soundfont,
                         std::uint64_t seed, int threads, const Progress& progress = {});

// Per hop of `samples` (16 kHz), 1 inside `spans` ([start, end] seconds), else 0.
std::vector<std::uint8_t> hop_labels(std::size_t samples, const std::vector<std::pair<double, double>>& spans);

// One detector example: inputs [hops][kVoiceInputs] (voice_detector_inputs) and labels [hops].
struct VoiceClip {
  std::vector<float> inputs;
  std::vector<float> labels;
  std::size_t hops() const { return labels.size(); }
};

// The analysis front end and the detector's inputs of `samples` (16 kHz mono), with `sung` as labels.
VoiceClip featurize_voice_clip(const std::vector<float>& samples, const std::vector<std::uint8_t>& sung);

// `count` random mixes of `seconds` each from `material` (deterministic for `seed`).
std::vector<VoiceClip> make_voice_clips(const VoiceMaterial& material, int count, double seconds, std::uint64_t seed,
                                        int threads, const Progress& progress = {});

}  // namespace t2s
