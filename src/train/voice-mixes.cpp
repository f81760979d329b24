#include "think2sing/train/voice-mixes.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "think2sing/audio/audio-decoder.h"
#include "think2sing/audio/feature-extractor.h"
#include "think2sing/audio/resampler.h"
#include "think2sing/audio/vocal-activity.h"
#include "think2sing/audio/voice-detector.h"
#include "think2sing/core/error.h"
#include "think2sing/core/parallel.h"
#include "think2sing/io/text-file.h"
#include "think2sing/synth/accompaniment.h"
#include "think2sing/synth/instrumental-piece.h"
#include "think2sing/synth/soundfont-render.h"
#include "think2sing/synth/voice-shift.h"

namespace t2s {
namespace fs = std::filesystem;
namespace {

constexpr int kRate = FeatureExtractor::kSampleRate;
constexpr int kHop = FeatureExtractor::kHop;

std::vector<float> read_analysis_rate(const fs::path& path) {
  AudioDecoder decoder(path);
  Resampler resampler(decoder.info().sample_rate, kRate);
  std::vector<float> block, out;
  bool more = true;
  while (more) {
    more = decoder.read_mono(block);
    resampler.process(block, !more, out);  // appends
  }
  return out;
}

double rms(const float* x, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += static_cast<double>(x[i]) * x[i];
  return n > 0 ? std::sqrt(s / static_cast<double>(n)) : 0.0;
}

// RMS over the samples of the labelled hops (all samples when none is labelled).
double sung_rms(const std::vector<float>& x, const std::vector<std::uint8_t>& sung) {
  double s = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::size_t hop = i / kHop;
    if (hop < sung.size() && sung[hop]) {
      s += static_cast<double>(x[i]) * x[i];
      ++n;
    }
  }
  return n > 0 ? std::sqrt(s / static_cast<double>(n)) : rms(x.data(), x.size());
}

// RBJ shelving biquad, in place.
void shelve(std::vector<float>& x, double freq_hz, double gain_db, bool high) {
  const double a = std::pow(10.0, gain_db / 40.0), w = 2.0 * std::numbers::pi * freq_hz / kRate;
  const double cw = std::cos(w), alpha = std::sin(w) / 2.0 * std::sqrt(2.0), sa = 2.0 * std::sqrt(a) * alpha;
  const double s = high ? -1.0 : 1.0;
  const double b0 = a * ((a + 1) - s * (a - 1) * cw + sa), b1 = 2 * s * a * ((a - 1) - s * (a + 1) * cw),
               b2 = a * ((a + 1) - s * (a - 1) * cw - sa), a0 = (a + 1) + s * (a - 1) * cw + sa,
               a1 = -2 * s * ((a - 1) + s * (a + 1) * cw), a2 = (a + 1) + s * (a - 1) * cw - sa;
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  for (auto& v : x) {
    const double y = (b0 * v + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2) / a0;
    x2 = x1;
    x1 = v;
    y2 = y1;
    y1 = y;
    v = static_cast<float>(y);
  }
}

// A crop of `n` samples from `t` at a random start (looped when `t` is shorter), with its labels.
void crop(const VoiceTrack& t, std::size_t n, std::mt19937_64& rng, std::vector<float>& audio,
          std::vector<std::uint8_t>& sung) {
  audio.assign(n, 0.0f);
  sung.assign((n - 1) / kHop + 1, 0);
  if (t.audio.empty()) return;
  const std::size_t len = t.audio.size();
  std::size_t start = 0;
  if (len > n) start = std::uniform_int_distribution<std::size_t>(0, (len - n) / kHop)(rng) * kHop;
  for (std::size_t i = 0; i < n; ++i) audio[i] = t.audio[(start + i) % len];
  for (std::size_t j = 0; j < sung.size(); ++j) {
    const std::size_t hop = (start / kHop + j) % std::max<std::size_t>(1, (len - 1) / kHop + 1);
    sung[j] = hop < t.sung.size() ? t.sung[hop] : 0;
  }
}

const VoiceTrack& pick(const std::vector<VoiceTrack>& v, std::size_t lo, std::size_t hi, std::mt19937_64& rng) {
  return v[std::uniform_int_distribution<std::size_t>(lo, hi - 1)(rng)];
}

// One of tracks[0, first) with probability `share` (always when those are all there are), else one of
// the rest: the real voices or bands among the synthetic ones.
const VoiceTrack& pick_part(const std::vector<VoiceTrack>& tracks, std::size_t first, double share, std::mt19937_64& rng) {
  const bool front = first > 0 && (first == tracks.size() || std::uniform_real_distribution<double>(0.0, 1.0)(rng) < share);
  return front ? pick(tracks, 0, first, rng) : pick(tracks, first, tracks.size(), rng);
}

// Per hop of `samples` (a clean voice), 1 inside its own vocal activity.
std::vector<std::uint8_t> activity_labels(const std::vector<float>& samples) {
  FeatureExtractor fe;
  fe.process(samples.data(), samples.size());
  fe.finish();
  std::vector<std::pair<double, double>> spans;
  for (const auto& p : detect_phrases(fe.hops())) spans.emplace_back(p.start, p.end);
  return hop_labels(samples.size(), spans);
}

}  // namespace

std::vector<std::uint8_t> hop_labels(std::size_t samples, const std::vector<std::pair<double, double>>& spans) {
  std::vector<std::uint8_t> out(samples > 0 ? (samples - 1) / kHop + 1 : 0, 0);
  for (const auto& [s, e] : spans) {
    const auto a = static_cast<std::size_t>(std::max(0.0, std::ceil(s / kHopSeconds)));
    const auto b = static_cast<std::size_t>(std::max(0.0, std::floor(e / kHopSeconds)));
    for (std::size_t j = a; j <= b && j < out.size(); ++j) out[j] = 1;
  }
  return out;
}

void add_corpus_material(VoiceMaterial& material, const fs::path& corpus, int max_songs, int threads,
                         const Progress& progress) {
  std::vector<fs::path> songs;
  for (const auto& e : fs::directory_iterator(corpus))
    if (e.is_directory() && fs::exists(e.path() / "meta.json")) songs.push_back(e.path());
  std::sort(songs.begin(), songs.end());
  if (songs.empty()) throw InputError(corpus.string(), "no corpus songs (folders with meta.json)");
  struct Song {
    fs::path dir;
    bool test = false;
    double reverb = 0.0;
  };
  std::vector<Song> chosen;
  int train = 0;
  for (const auto& dir : songs) {
    const auto meta = nlohmann::json::parse(read_text_file(dir / "meta.json"), nullptr, false);
    if (meta.is_discarded() || !meta.is_object()) throw InputError((dir / "meta.json").string(), "not a JSON object");
    const bool test = meta.value("split", "train") == "test";
    if (!test && train >= max_songs) continue;
    train += !test;
    double reverb = 0.0;
    if (meta.contains("band") && meta["band"].is_object()) reverb = meta["band"].value("voice_reverb", 0.0);
    chosen.push_back({dir, test, reverb});
  }
  struct Loaded {
    VoiceTrack voice, band, mix;
    bool test = false;
  };
  std::vector<Loaded> loaded(chosen.size());
  std::mutex lock;
  std::int64_t done = 0;
  parallel_for(chosen.size(), threads, [&](std::size_t i, int) {
    const Song& s = chosen[i];
    Loaded& l = loaded[i];
    l.test = s.test;
    const std::string name = s.dir.filename().string();
    std::vector<float> vocal = read_analysis_rate(s.dir / "vocal.wav");
    std::vector<float> mix = read_analysis_rate(s.dir / "mix.wav");
    vocal.resize(mix.size(), 0.0f);
    const auto sung = activity_labels(vocal);
    // The mix's voice: the stem in the corpus' room; the band is what the voice does not explain.
    std::vector<float> wet = vocal;
    if (s.reverb > 0.0) in_room(wet, kRate, s.reverb);
    double vm = 0.0, vv = 0.0;
    for (std::size_t k = 0; k < mix.size(); ++k) {
      vm += static_cast<double>(wet[k]) * mix[k];
      vv += static_cast<double>(wet[k]) * wet[k];
    }
    const double scale = vv > 0.0 ? vm / vv : 0.0;
    std::vector<float> band(mix.size());
    for (std::size_t k = 0; k < mix.size(); ++k) band[k] = static_cast<float>(mix[k] - scale * wet[k]);
    l.voice = {name, std::move(vocal), sung};
    l.band = {name, std::move(band), {}};
    l.mix = {name, std::move(mix), sung};
    std::lock_guard<std::mutex> g(lock);
    progress(++done, static_cast<std::int64_t>(chosen.size()), "corpus songs");
  });
  for (auto& l : loaded) {
    if (l.test) {
      material.held_out.push_back(std::move(l.mix));
    } else {
      material.voices.push_back(std::move(l.voice));
      material.bands.push_back(std::move(l.band));
      material.mixes.push_back(std::move(l.mix));
    }
  }
}

namespace {

// `voice` and its pitch-shifted copies, at the front of the voice list (with the real voices).
void add_real_voice(VoiceMaterial& material, VoiceTrack voice) {
  std::vector<VoiceTrack> copies;
  for (double semitones : {-4.0, -2.0, 2.0, 4.0}) {
    VoiceTrack shifted{fmt::format("{}{:+.0f}", voice.name, semitones), voice.audio, voice.sung};
    shift_voice(shifted.audio, kRate, semitones, std::pow(2.0, semitones / 36.0));
    shifted.audio.resize(voice.audio.size(), 0.0f);
    copies.push_back(std::move(shifted));
  }
  copies.push_back(std::move(voice));
  const auto at = material.voices.begin() + static_cast<std::ptrdiff_t>(material.real_voices);
  material.real_voices += copies.size();
  material.voices.insert(at, std::make_move_iterator(copies.begin()), std::make_move_iterator(copies.end()));
}

}  // namespace

void add_clean_voice(VoiceMaterial& material, const fs::path& audio) {
  std::vector<float> samples = read_analysis_rate(audio);
  auto sung = activity_labels(samples);
  if (std::find(sung.begin(), sung.end(), 1) == sung.end())
    throw InputError(audio.string(), "no singing found in this clean voice");
  add_real_voice(material, {audio.stem().string(), std::move(samples), std::move(sung)});
}

void add_annotated_voice(VoiceMaterial& material, const fs::path& audio) {
  fs::path json_path = audio;
  json_path.replace_extension(".json");
  const auto j = nlohmann::json::parse(read_text_file(json_path), nullptr, false);
  if (j.is_discarded() || !j.contains("voiced") || !j["voiced"].is_array())
    throw InputError(json_path.string(), "no \"voiced\" list of [start, end] stretches");
  std::vector<std::pair<double, double>> spans;
  for (const auto& s : j["voiced"]) {
    if (!s.is_array() || s.size() != 2 || !s[0].is_number() || !s[1].is_number())
      throw InputError(json_path.string(), "a \"voiced\" entry is not [start, end]");
    spans.emplace_back(s[0].get<double>(), s[1].get<double>());
  }
  std::vector<float> samples = read_analysis_rate(audio);
  auto sung = hop_labels(samples.size(), spans);
  add_real_voice(material, {audio.stem().string(), std::move(samples), std::move(sung)});
}

void add_instrumental(VoiceMaterial& material, const fs::path& audio) {
  // Real instrumentals lead the band list (make_voice_clips draws them by their own share).
  material.bands.insert(material.bands.begin() + static_cast<std::ptrdiff_t>(material.real_bands),
                        VoiceTrack{audio.stem().string(), read_analysis_rate(audio), {}});
  ++material.real_bands;
}

void add_soundfont_bands(VoiceMaterial& material, int count, double seconds, const fs::path& soundfont,
                         std::uint64_t seed, int threads, const Progress& progress) {
  const fs::path scratch = fs::temp_directory_path() / fmt::format("t2s-voice-bands-{}", seed);
  fs::create_directories(scratch);
  std::vector<VoiceTrack> rendered(static_cast<std::size_t>(std::max(0, count)));
  std::mutex lock;
  std::int64_t done = 0;
  parallel_for(rendered.size(), threads, [&](std::size_t i, int) {
    std::mt19937_64 rng(seed * 7919ULL + i);
    const fs::path dir = scratch / std::to_string(i);
    fs::create_directories(dir);
    const StereoAudio band = render_soundfont(random_instrumental_midi(seconds, rng), kRate, seconds, dir, soundfont);
    std::vector<float> mono(band.left.size());
    for (std::size_t k = 0; k < mono.size(); ++k) mono[k] = 0.5f * (band.left[k] + band.right[k]);
    rendered[i] = {fmt::format("soundfont-{}", i), std::move(mono), {}};
    std::lock_guard<std::mutex> g(lock);
    progress(++done, count, "soundfont bands");
  });
  fs::remove_all(scratch);
  const auto at = material.bands.begin() + static_cast<std::ptrdiff_t>(material.real_bands);
  material.real_bands += rendered.size();
  material.bands.insert(at, std::make_move_iterator(rendered.begin()), std::make_move_iterator(rendered.end()));
}

VoiceClip featurize_voice_clip(const std::vector<float>& samples, const std::vector<std::uint8_t>& sung) {
  FeatureExtractor fe;
  fe.keep_hop_mel();
  fe.process(samples.data(), samples.size());
  fe.finish();
  VoiceClip c;
  c.inputs = voice_detector_inputs(fe.hops(), fe.hop_mel());
  c.labels.resize(fe.hops().size(), 0.0f);
  for (std::size_t j = 0; j < c.labels.size() && j < sung.size(); ++j) c.labels[j] = sung[j];
  return c;
}

std::vector<VoiceClip> make_voice_clips(const VoiceMaterial& material, int count, double seconds, std::uint64_t seed,
                                        int threads, const Progress& progress) {
  if (material.voices.empty() || material.bands.empty())
    throw UserError("voice detector training needs at least one voice and one band");
  const auto n = static_cast<std::size_t>(seconds * kRate);
  std::vector<VoiceClip> clips(static_cast<std::size_t>(count));
  std::mutex lock;
  std::int64_t done = 0;
  parallel_for(clips.size(), threads, [&](std::size_t i, int) {
    std::mt19937_64 rng(seed * 1000003ULL + i);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<float> voice(n, 0.0f), band(n, 0.0f), mix(n, 0.0f);
    std::vector<std::uint8_t> sung, unused;
    const double kind = u(rng);
    if (kind < 0.15 && !material.mixes.empty()) {  // a corpus song as the corpus mixed it
      crop(pick(material.mixes, 0, material.mixes.size(), rng), n, rng, mix, sung);
    } else {
      const bool with_voice = kind >= 0.35, with_band = kind < 0.9;
      if (with_voice) {
        crop(pick_part(material.voices, material.real_voices, 0.15, rng), n, rng, voice, sung);
        const double wet = 0.4 * u(rng);
        if (wet > 0.02) in_room(voice, kRate, wet);
      } else {
        sung.assign((n - 1) / kHop + 1, 0);
      }
      if (with_band) {
        crop(pick_part(material.bands, material.real_bands, 0.45, rng), n, rng, band, unused);
        if (u(rng) < 0.25) {  // a denser band: a second one under it
          std::vector<float> second;
          crop(pick(material.bands, 0, material.bands.size(), rng), n, rng, second, unused);
          const double g = std::pow(10.0, (-9.0 + 9.0 * u(rng)) / 20.0) * rms(band.data(), n) /
                           std::max(1e-9, rms(second.data(), n));
          for (std::size_t k = 0; k < n; ++k) band[k] += static_cast<float>(g * second[k]);
        }
        if (u(rng) < 0.4) in_room(band, kRate, 0.5 * u(rng));  // the band in a room of its own
        shelve(band, 200.0 + 400.0 * u(rng), -6.0 + 12.0 * u(rng), false);
        shelve(band, 2000.0 + 4000.0 * u(rng), -6.0 + 12.0 * u(rng), true);
      }
      const double snr_db = -8.0 + 20.0 * u(rng);
      const double rv = with_voice ? sung_rms(voice, sung) : 0.0, rb = with_band ? rms(band.data(), n) : 0.0;
      const double gv = with_voice ? 1.0 : 0.0;
      const double gb = !with_band || rb <= 0.0 ? 0.0 : !with_voice || rv <= 0.0 ? 1.0 : rv / rb * std::pow(10.0, -snr_db / 20.0);
      for (std::size_t k = 0; k < n; ++k) mix[k] = static_cast<float>(gv * voice[k] + gb * band[k]);
    }
    if (u(rng) < 0.5) {  // a noise floor (hiss, room tone) 35 to 65 dB under the mix
      const double floor_rms = rms(mix.data(), n) * std::pow(10.0, (-65.0 + 30.0 * u(rng)) / 20.0);
      std::normal_distribution<float> g(0.0f, 1.0f);
      float low = 0.0f;
      for (auto& v : mix) {
        low = 0.9f * low + 0.1f * g(rng);  // tilted towards the low end
        v += static_cast<float>(floor_rms * 4.36 * low);  // 4.36: 1 / the filtered noise's std
      }
    }
    shelve(mix, 300.0, -6.0 + 12.0 * u(rng), false);
    shelve(mix, 3000.0, -6.0 + 12.0 * u(rng), true);
    float peak = 0.0f;
    for (float v : mix) peak = std::max(peak, std::abs(v));
    const double level = std::pow(10.0, (-20.0 + 19.0 * u(rng)) / 20.0);  // peak -20 to -1 dBFS
    if (peak > 0.0f)
      for (auto& v : mix) v = static_cast<float>(v / peak * level);
    clips[i] = featurize_voice_clip(mix, sung);
    std::lock_guard<std::mutex> g(lock);
    progress(++done, count, "training mixes");
  });
  return clips;
}

}  // namespace t2s
