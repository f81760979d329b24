#include "think2sing/synth/corpus.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <random>
#include <set>

#include <nlohmann/json.hpp>

#include "think2sing/core/atomic-file.h"
#include "think2sing/core/error.h"
#include "think2sing/core/parallel.h"
#include "think2sing/head/head-model.h"
#include "think2sing/io/wav-file.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/synth/accompaniment.h"
#include "think2sing/synth/lyric-bank.h"
#include "think2sing/synth/performer.h"
#include "think2sing/synth/score.h"
#include "think2sing/synth/singer.h"
#include "think2sing/synth/soundfont-render.h"
#include "think2sing/synth/voice-shift.h"

namespace t2s {
namespace {

constexpr int kSampleRate = 16000;
constexpr double kACappellaShare = 1.0 / 8.0;  // songs without a band

std::uint64_t song_seed(std::uint64_t seed, int index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index) + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Lyric-disjoint corpora: every 10th song by its seed is a test song.
bool hashed_test_song(std::uint64_t seed, int index) { return song_seed(seed ^ 0x7E57ull, index) % 10 == 0; }

// A lyric-disjoint corpus's test songs: every 10th by the seed's hash; when none of a corpus of two
// or more songs is one, its first song (so that a small corpus still has a held-out song).
bool lyric_test_song(std::uint64_t seed, int index, int songs) {
  if (hashed_test_song(seed, index)) return true;
  if (index != 0 || songs < 2) return false;
  for (int i = 1; i < songs; ++i)
    if (hashed_test_song(seed, i)) return false;
  return true;
}

// min..max lines (14-20 by default) with an emotional arc: a main emotion, a contrasting one, and neutral verses.
// `part`: 0 = the whole bank, 1 = only held-out lines, 2 = only the others.
std::vector<std::pair<std::string, Emotion>> choose_lines(std::mt19937_64& rng, int part, int min_lines, int max_lines) {
  const auto& bank = lyric_bank();
  std::uniform_int_distribution<int> count(min_lines, max_lines);
  std::uniform_int_distribution<int> emo(0, 5);
  const Emotion main = kAllEmotions[emo(rng)];
  Emotion other = kAllEmotions[emo(rng)];
  if (other == main) other = Emotion::kNeutral;
  const int n = count(rng);
  std::vector<std::pair<std::string, Emotion>> lines;
  std::set<std::size_t> used;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    double r = u(rng);
    Emotion e = r < 0.55 ? main : r < 0.85 ? other : Emotion::kNeutral;
    std::vector<std::size_t> pool;
    for (std::size_t k = 0; k < bank.size(); ++k)
      if (bank[k].emotion == e && !used.count(k) && (part == 0 || held_out_line(bank[k]) == (part == 1))) pool.push_back(k);
    if (pool.empty()) continue;
    std::size_t k = pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)];
    used.insert(k);
    lines.emplace_back(bank[k].text, e);
  }
  return lines;
}

// Applies each line's emotional gain to the vocal, ramping during the rests.
void shape_dynamics(std::vector<float>& vocal, const Score& score, const ScoreTiming& timing, const SingerProfile& singer) {
  std::vector<double> gain_db(vocal.size(), 0.0);
  std::vector<double> line_start(score.lines.size(), 1e9), line_end(score.lines.size(), 0.0);
  for (const auto& n : timing.notes) {
    line_start[n.line] = std::min(line_start[n.line], n.start);
    line_end[n.line] = std::max(line_end[n.line], n.end);
  }
  for (std::size_t i = 0; i < vocal.size(); ++i) {
    const double t = static_cast<double>(i) / kSampleRate;
    // The gain of the line in progress, or of the next line during a rest.
    std::size_t l = 0;
    while (l + 1 < score.lines.size() && t > line_end[l] + 0.05) ++l;
    double g = emotion_gain_db(score.lines[l].emotion, singer);
    if (l > 0 && t < line_start[l]) {
      double prev = emotion_gain_db(score.lines[l - 1].emotion, singer);
      double span = std::max(0.01, line_start[l] - line_end[l - 1]);
      double x = std::clamp((t - line_end[l - 1]) / span, 0.0, 1.0);
      g = prev + (g - prev) * x;
    }
    vocal[i] *= static_cast<float>(std::pow(10.0, g / 20.0));
  }
}

void write_clip(const CorpusOptions& o, int index, const std::map<std::string, Pronunciation>& lexicon,
                const std::vector<SingerProfile>& singers, const HeadModel& head, double* seconds) {
  namespace fs = std::filesystem;
  std::mt19937_64 rng(song_seed(o.seed, index));
  const SingerProfile& singer = singers[static_cast<std::size_t>(index) % singers.size()];
  const std::string name = clip_name(index);
  const fs::path final_dir = o.output / name;
  const fs::path tmp_dir = o.output / ("." + name + ".tmp");
  fs::remove_all(tmp_dir);
  fs::create_directories(tmp_dir);

  const bool test_song = o.lyric_disjoint && lyric_test_song(o.seed, index, o.songs);
  auto lines = choose_lines(rng, o.lyric_disjoint ? (test_song ? 1 : 2) : 0, o.min_lines, o.max_lines);
  ScoreStyle style;
  style.transpose = singer.transpose;
  Score score = compose_score(name, lines, lexicon, style, rng);
  ScoreTiming timing = score_timing(score);
  const std::string xml = festival_score_xml(score);
  write_file_atomic(tmp_dir / "score.xml", xml);
  festival_sing(tmp_dir / "score.xml", tmp_dir / "festival.wav", singer.voice);
  MonoAudio sung = read_mono_audio(tmp_dir / "festival.wav");
  fs::remove(tmp_dir / "festival.wav");
  if (sung.sample_rate != kSampleRate) throw InternalError("festival sang at " + std::to_string(sung.sample_rate) + " Hz, expected 16 kHz");
  std::vector<float> vocal = std::move(sung.samples);
  vocal.resize(static_cast<std::size_t>(std::ceil(timing.duration * kSampleRate)), 0.0f);
  shift_voice(vocal, kSampleRate, singer.pitch_shift, singer.formant_scale);
  shape_dynamics(vocal, score, timing, singer);
  color_voice(vocal, kSampleRate, singer, rng);
  float peak = 0.0f;
  for (float v : vocal) peak = std::max(peak, std::abs(v));
  if (peak > 0.95f)
    for (auto& v : vocal) v *= 0.95f / peak;
  write_wav(tmp_dir / "vocal.wav", vocal, kSampleRate);
  // The band, and the voice 3-15 dB above it (three songs in four) or below it, in a room; one song in
  // kACappellaShare sings alone in the room (users bring a-cappella recordings too, and a model that
  // never heard a voice without a band lost the jaw-voicing link on them).
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const bool a_cappella = u01(rng) < kACappellaShare;
  const Arrangement band = a_cappella ? Arrangement{} : arrange_band(score, timing, rng);
  const double level = (3.0 + 12.0 * u01(rng)) * (u01(rng) < 0.75 ? 1.0 : -1.0);
  const double reverb = 0.05 + 0.25 * u01(rng);
  StereoAudio backing;
  backing.sample_rate = kSampleRate;
  if (!a_cappella) backing = render_soundfont(band.midi, kSampleRate, timing.duration, tmp_dir);
  const Mix mix = mix_tracks(vocal, backing, level, reverb);
  write_wav(tmp_dir / "mix.wav", mix.interleaved, kSampleRate, 2);
  write_file_atomic(tmp_dir / "lyrics.lrc", write_lrc(score_lyrics(score)));
  MotionSequence motion = perform(score, timing, vocal, kSampleRate, singer, head, rng);
  write_motion(tmp_dir / "motion.npz", motion);

  nlohmann::ordered_json meta;
  meta["song_id"] = name;
  meta["singer_id"] = singer.name;
  meta["voice"] = singer.voice_name;
  if (a_cappella) {
    meta["band"] = {{"style", "a-cappella"}, {"voice_reverb", std::round(reverb * 100.0) / 100.0}};
  } else {
    meta["band"] = {{"style", band.style},
                    {"programs", {{"chords", band.chord_program}, {"bass", band.bass_program}, {"lead", band.lead_program}}},
                    {"soundfont", find_soundfont().filename().string()},
                    {"voice_over_band_db", std::round(level * 10.0) / 10.0},
                    {"voice_reverb", std::round(reverb * 100.0) / 100.0}};
  }
  if (o.lyric_disjoint) meta["split"] = test_song ? "test" : "train";
  meta["tempo_bpm"] = score.bpm;
  meta["beats_per_bar"] = score.beats_per_bar;
  meta["key_midi"] = score.tonic_midi;
  meta["mode"] = score.minor ? "minor" : "major";
  meta["duration_s"] = timing.duration;
  meta["fps"] = motion.fps;
  meta["head_model"] = head.id();
  meta["seed"] = o.seed;
  meta["beats"] = timing.beat_times;
  nlohmann::ordered_json jl = nlohmann::ordered_json::array();
  auto lyr = score_lyrics(score);
  for (std::size_t l = 0; l < score.lines.size(); ++l) {
    jl.push_back({{"text", score.lines[l].text}, {"emotion", std::string(emotion_name(score.lines[l].emotion))},
                  {"start", lyr.lines[l].start}, {"end", lyr.lines[l].end}});
  }
  meta["lines"] = jl;
  nlohmann::ordered_json jn = nlohmann::ordered_json::array();
  // As sung: the shifted voices sing their score's notes that many semitones up.
  const int shift = static_cast<int>(std::lround(singer.pitch_shift));
  for (const auto& n : timing.notes) jn.push_back({n.start, n.end, n.midi + shift, n.line});
  meta["notes"] = jn;  // [start s, end s, MIDI, line]
  // The phones Festival sings, as the performer's mouth articulates them (score_phones).
  nlohmann::ordered_json jp = nlohmann::ordered_json::array();
  for (const auto& p : score_phones(score, timing))
    jp.push_back({std::round(p.start * 1000.0) / 1000.0, std::round(p.end * 1000.0) / 1000.0, p.phone,
                  std::string(viseme_name(p.viseme)), p.line, p.word});
  meta["phones"] = jp;  // [start s, end s, IPA, viseme, line, word]
  write_file_atomic(tmp_dir / "meta.json", meta.dump(1) + "\n");
  fs::remove_all(final_dir);
  fs::rename(tmp_dir, final_dir);
  *seconds = timing.duration;
}

}  // namespace

std::string clip_name(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "song-%04d", index);
  return buf;
}

CorpusSummary synthesize_corpus(const CorpusOptions& o, const Progress& progress) {
  namespace fs = std::filesystem;
  if (o.songs < 1) throw UserError("--songs must be at least 1");
  if (o.min_lines < 1 || o.max_lines < o.min_lines) throw UserError("--lines-per-song must be MIN-MAX with 1 <= MIN <= MAX");
  std::error_code ec;
  fs::create_directories(o.output, ec);
  if (ec) throw UserError("cannot create '" + o.output.string() + "': " + ec.message());
  auto head = load_head_model("t2s-head-v1");
  const auto singers = make_singers(o.singers, o.seed);
  // One lexicon lookup for every word of the bank.
  std::set<std::string> words;
  for (const auto& line : lyric_bank())
    for (const auto& w : lyric_words(line.text)) words.insert(w);
  const auto lexicon = festival_pronunciations({words.begin(), words.end()});

  CorpusSummary summary;
  std::atomic<int> done{0};
  std::mutex mutex;
  parallel_for(static_cast<std::size_t>(o.songs), std::max(1, o.threads), [&](std::size_t index, int worker) {
    const int i = static_cast<int>(index);
    double seconds = 0.0;
    const bool skip = fs::exists(o.output / clip_name(i) / "meta.json");
    if (!skip) write_clip(o, i, lexicon, singers, *head, &seconds);
    {
      std::lock_guard lock(mutex);
      (skip ? summary.skipped : summary.written) += 1;
      summary.seconds_of_audio += seconds;
    }
    const int d = ++done;
    if (worker == 0) progress(d, o.songs, clip_name(i));
  });
  progress(o.songs, o.songs, "done");
  return summary;
}

}  // namespace t2s
