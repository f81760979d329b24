// The offline Sing-CoT backend: the same four steps without a language model. It sees only the
// lyrics, the audio analysis and the AGRA index.
#include <algorithm>
#include <array>
#include <map>

#include "think2sing/annotate/vocabulary.h"
#include "think2sing/reasoning/acoustic-affect.h"
#include "think2sing/reasoning/emotion-lexicon.h"
#include "think2sing/reasoning/emotion-palette.h"
#include "think2sing/reasoning/sing-cot.h"

namespace t2s {
namespace {

nlohmann::json subs_json(const std::vector<MotionSubtitle>& subs) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& s : subs)
    a.push_back({{"start", s.start}, {"end", s.end}, {"region", region_name(s.region)}, {"description", s.description}});
  return a;
}

MotionMeaning meaning(Region region, MotionKind kind, MotionIntensity intensity) {
  return MotionMeaning{region, {kind}, region == Region::kEyes || region == Region::kNeck ? MotionIntensity::kNone : intensity};
}

// Without exemplars (no retrieval): the paper's emotion cues (sadness: furrowed brows and lowered
// eyelids; joy: more frequent smiling) as one event per region over the line.
std::vector<MotionSubtitle> emotion_prior(const AnalyzedLine& l, Emotion e, double arousal, int line) {
  const auto strength = arousal >= 0.6 ? MotionIntensity::kStrongly : MotionIntensity::kSlightly;
  std::vector<MotionMeaning> m;
  switch (e) {
    case Emotion::kJoyful:
      m = {meaning(Region::kMouth, MotionKind::kSmileSinging, strength), meaning(Region::kEyebrows, MotionKind::kBrowRaise, MotionIntensity::kSlightly)};
      break;
    case Emotion::kTender:
      m = {meaning(Region::kMouth, MotionKind::kSmileClosed, MotionIntensity::kSlightly), meaning(Region::kNeck, MotionKind::kTiltLeft, MotionIntensity::kNone)};
      break;
    case Emotion::kHopeful:
      m = {meaning(Region::kEyebrows, MotionKind::kBrowRaise, MotionIntensity::kSlightly), meaning(Region::kNeck, MotionKind::kHeadUp, MotionIntensity::kNone)};
      break;
    case Emotion::kSad:
      m = {meaning(Region::kEyebrows, MotionKind::kBrowLower, MotionIntensity::kSlightly), meaning(Region::kMouth, MotionKind::kFrown, MotionIntensity::kSlightly),
           meaning(Region::kEyes, MotionKind::kEyeSquint, MotionIntensity::kNone)};
      break;
    case Emotion::kAngry:
      m = {meaning(Region::kEyebrows, MotionKind::kBrowLower, strength), meaning(Region::kMouth, MotionKind::kFrown, strength)};
      break;
    case Emotion::kNeutral:
      if (l.descriptors.rate == Level::kHigh) m = {meaning(Region::kNeck, MotionKind::kSway, MotionIntensity::kNone)};
      break;
  }
  std::vector<MotionSubtitle> out;
  for (const auto& mm : m) out.push_back({l.start, l.end, mm.region, describe(mm, 0, true), line + 1});
  return out;
}

// Where a face region of a line without an exemplar event moves: the brows around the line's
// highest voiced note, the eyes over its phrase-final stretch (at most 2.5 s), the mouth over the
// whole line. nullopt when the line is too short for the region.
std::optional<MotionSubtitle> acoustic_moment(const AnalyzedLine& l, Region region, const SingingFeatures& singing, int line) {
  const double length = l.end - l.start;
  if (length < 0.6) return std::nullopt;
  double peak = l.start + 0.35 * length, best_f0 = 0.0;
  const FrameFeatures& f = singing.frames;
  for (std::size_t k = static_cast<std::size_t>(std::max(0.0, std::ceil(l.start * f.fps))); f.fps > 0.0 && k < f.frames() && f.time(k) < l.end; ++k)
    if (f.f0_hz[k] > best_f0) best_f0 = f.f0_hz[k], peak = f.time(k);
  MotionSubtitle s{l.start, l.end, region, "", line + 1};
  if (region == Region::kEyebrows) {
    s.start = std::max(l.start, peak - 0.5);
    s.end = std::min(l.end, s.start + 1.2);
  } else if (region == Region::kEyes) {
    s.start = std::max(l.start, l.end - std::min(2.5, 0.4 * length));
    if (s.end - s.start < 0.6) s.start = l.start;
  }
  return s;
}

// The face events of a line whose lyrics retrieval cannot read (another language, no text): the
// exemplar's events keep their timing (AGRA found them by the acoustics and the emotion), their
// meanings are chosen from the emotion's palette and spread over it across the song; a region the
// exemplar leaves still gets one event at the line's acoustic moment.
void compose_region(const AnalyzedLine& l, int line, Region region, Emotion emotion, double arousal,
                    std::vector<MotionSubtitle> events, const SingingFeatures& singing, MeaningBalancer& balancer,
                    std::optional<MotionSubtitle>& previous, std::vector<MotionSubtitle>& out) {
  const auto palette = emotion_palette(emotion, region, arousal);
  if (palette.empty()) {
    for (auto& e : events) out.push_back(std::move(e));
    return;
  }
  if (events.empty())
    if (auto s = acoustic_moment(l, region, singing, line)) events.push_back(*s);
  std::stable_sort(events.begin(), events.end(), [](const MotionSubtitle& a, const MotionSubtitle& b) { return a.start < b.start; });
  for (auto& e : events) {
    std::optional<MotionMeaning> before;
    double gap = 1e9;
    if (previous) before = parse_meaning(region, previous->description), gap = e.start - previous->end;
    const MotionMeaning m = balancer.choose(region, palette, before, gap);
    // Eyes close for the end of a long event only (a singer does not keep them shut for long).
    if (!m.kinds.empty() && m.kinds.front() == MotionKind::kEyeClose && e.end - e.start > 3.0) e.start = e.end - 2.5;
    e.description = describe(m, 0, true);
    e.line_number = line + 1;
    previous = e;
    out.push_back(std::move(e));
  }
}

// An exemplar's event warped onto a shorter line can come out shorter than the format's minimum
// for its region (a neck turn under 0.5 s): it grows to that minimum around its centre, inside the
// clip and short of the region's next event, so the draft keeps the format and validation need not
// send the line back for it. One that has no room stays as it is (the rounds repair it).
void meet_minimum_durations(std::vector<MotionSubtitle>& events, double clip_end) {
  const ValidationRules rules;
  for (std::size_t i = 0; i < events.size(); ++i) {
    auto& s = events[i];
    const double need = rules.min_duration(s.region);
    if (s.end - s.start >= need) continue;
    const double lo = i > 0 ? events[i - 1].end : 0.0;
    const double hi = std::min(i + 1 < events.size() ? events[i + 1].start : clip_end, clip_end > 0.0 ? clip_end : 1e30);
    if (hi - lo < need) continue;
    const double start = std::clamp(0.5 * (s.start + s.end) - 0.5 * need, lo, hi - need);
    s.start = start;
    s.end = start + need;
  }
}

// Timing findings (too short, overlapping, outside the clip) are fixed by constraint repair and
// keep the exemplar; the others (vocabulary, flickers, long closures, ...) take the next-best one.
bool needs_other_exemplar(const Feedback& fb, int line, Region region) {
  for (const auto& f : fb.findings) {
    if (f.line != line || (f.region && *f.region != region)) continue;
    if (f.code != "too_short" && f.code != "overlap" && f.code != "outside_clip" && f.code != "reversed") return true;
  }
  return false;
}

class OfflineReasoner final : public SingCotBackend {
 public:
  explicit OfflineReasoner(std::uint64_t seed) : seed_(seed) {}
  std::string name() const override { return "offline"; }

  EmotionResult lyrics2emo(const SingCotInput& in, const Feedback&, StepRecord& rec) override {
    EmotionResult r;
    arousal_.assign(in.lines.size(), 0.5);
    language_ = lyrics_language(in);
    const auto acoustic = acoustic_affect(in.lines, in.singing);
    std::map<Emotion, double> votes;
    nlohmann::json lines = nlohmann::json::array();
    std::vector<Affect> lyric(in.lines.size());
    double song_valence = 0.0;  // the lexicon's valence over the song's words
    int song_words = 0;
    for (std::size_t i = 0; i < in.lines.size(); ++i) {
      lyric[i] = lyric_affect(in.lines[i].text, language_);
      song_valence += lyric[i].valence * lyric[i].hits;
      song_words += lyric[i].hits;
    }
    if (song_words > 0) song_valence /= song_words;
    for (std::size_t i = 0; i < in.lines.size(); ++i) {
      const auto& l = in.lines[i];
      // A line whose words the lexicon does not know is read from its singing, in the context of
      // the song's other lines: half the acoustic valence, half the song's lexicon valence.
      AcousticAffect a = acoustic[i];
      if (lyric[i].hits == 0 && song_words > 0 && a.valence_weight > 0.0) a.valence = 0.5 * a.valence + 0.5 * song_valence;
      Affect combined;
      const Emotion e = classify_affect(lyric[i], a, &combined);
      r.lines.push_back(e);
      arousal_[i] = combined.arousal;
      votes[e] += (l.end - l.start) * (e == Emotion::kNeutral ? 0.5 : 1.0);
      const auto& c = acoustic[i].cues;
      lines.push_back({{"text", l.text}, {"levels", describe_levels(l.descriptors)}, {"emotion", emotion_name(e)},
                       {"valence", combined.valence}, {"arousal", combined.arousal}, {"lexicon_words", lyric[i].hits},
                       {"acoustic", {{"valence", acoustic[i].valence}, {"arousal", acoustic[i].arousal},
                                     {"valence_weight", acoustic[i].valence_weight}, {"loudness", c.loudness}, {"pitch", c.pitch},
                                     {"range", c.range}, {"rate", c.rate}, {"brightness", c.brightness}}}});
    }
    for (const auto& [e, w] : votes)
      if (votes[r.song] < w) r.song = e;
    rec.input = {{"lines", in.lines.size()}};
    rec.output = {{"song", emotion_name(r.song)}, {"language", language_code(language_)},
                  {"mode", melodic_mode(in.singing.frames.f0_hz, in.singing.frames.fps)}, {"lines", lines}};
    return r;
  }

  Draft emo2subs(const SingCotInput& in, const EmotionResult& emo, const std::vector<std::vector<Exemplar>>& exemplars,
                 const Feedback& fb, StepRecord& rec) override {
    if (fb.round == 1) rank_.assign(in.lines.size(), {});
    rank_.resize(in.lines.size());
    Draft d;
    nlohmann::json chosen = nlohmann::json::array();
    const bool lexical_language = language_ == LyricLanguage::kEnglish || language_ == LyricLanguage::kUnknown;
    MeaningBalancer balancer;
    std::array<std::optional<MotionSubtitle>, 4> previous;  // per region: the last composed event
    for (std::size_t i = 0; i < in.lines.size(); ++i) {
      const int line = static_cast<int>(i);
      const auto& l = in.lines[i];
      const Emotion emotion = emo.lines.at(i);
      const auto& ex = i < exemplars.size() ? exemplars[i] : std::vector<Exemplar>{};
      if (ex.empty()) {
        for (auto& s : emotion_prior(l, emotion, arousal_.at(i), line)) {
          // The neck cue stays; another language's face events are composed from the palette.
          if (lexical_language || s.region == Region::kNeck) d.subtitles.push_back(std::move(s));
        }
        if (!lexical_language)
          for (Region region : {Region::kEyebrows, Region::kEyes, Region::kMouth})
            compose_region(l, line, region, emotion, arousal_.at(i), {}, in.singing, balancer,
                           previous[static_cast<std::size_t>(region)], d.subtitles);
        chosen.push_back(lexical_language ? nlohmann::json(nullptr) : nlohmann::json({{"composed", true}}));
        continue;
      }
      // Lyrics that matched no indexed line: the exemplars carry acoustics and emotion, not words.
      const bool lexical = std::any_of(ex.begin(), ex.end(), [](const Exemplar& e) { return e.bm25 > 0.0; });
      // Each region of a line transfers the events of one exemplar, the best by that region's AGRA
      // score; feedback on a region of the line moves that region to its next-best exemplar.
      nlohmann::json picks = nlohmann::json::object();
      for (std::size_t r = 0; r < kAllRegions.size(); ++r) {
        const Region region = kAllRegions[r];
        int& rank = rank_[i][static_cast<std::size_t>(region)];
        if (needs_other_exemplar(fb, line, region)) ++rank;
        std::vector<const Exemplar*> order;
        for (const auto& e : ex) order.push_back(&e);
        std::stable_sort(order.begin(), order.end(),
                         [r](const Exemplar* a, const Exemplar* b) { return a->region_score[r] > b->region_score[r]; });
        const auto& e = *order[std::min<std::size_t>(static_cast<std::size_t>(rank), order.size() - 1)];
        std::vector<MotionSubtitle> events;
        for (auto s : e.events) {
          if (s.region != region) continue;
          s.line_number = line + 1;
          events.push_back(std::move(s));
        }
        if (lexical || region == Region::kNeck) {
          meet_minimum_durations(events, in.duration);
          for (auto& s : events) d.subtitles.push_back(std::move(s));
        } else {
          compose_region(l, line, region, emotion, arousal_.at(i), std::move(events), in.singing, balancer, previous[r], d.subtitles);
        }
        picks[std::string(region_name(region))] = {{"line_id", e.line_id}, {"rank", rank}, {"score", e.region_score[r]}, {"composed", !lexical && region != Region::kNeck}};
      }
      chosen.push_back(picks);
    }
    rec.input = {{"round", fb.round}, {"feedback", fb.text()}};
    rec.output = {{"exemplars", chosen}, {"subtitles", subs_json(d.subtitles)}};
    return d;
  }

  Draft refine(const SingCotInput& in, const Draft& draft, const Feedback& fb, StepRecord& rec) override {
    Draft d;
    for (auto s : draft.subtitles) {
      auto text = normalise_description(s.region, s.description);
      if (!text) continue;  // outside the vocabulary and not understood: left out
      s.description = *text;
      d.subtitles.push_back(std::move(s));
    }
    d.subtitles = merge_adjacent(std::move(d.subtitles));
    if (fb.round > 1) {
      // Constraint repair after feedback (the lines it named also took their next-best exemplar).
      ValidationRules rules;
      rules.duration = in.duration;
      d.subtitles = repair_subtitles(std::move(d.subtitles), rules);
    }
    // Phrasing: successive events of a region take successive synonyms (linguistic diversity).
    std::map<std::string, std::uint64_t> variant;  // per region and meaning
    for (auto& s : d.subtitles)
      if (auto m = parse_meaning(s.region, s.description))
        s.description = describe(*m, seed_ + variant[std::string(region_name(s.region)) + s.description]++);
    rec.input = {{"draft", draft.subtitles.size()}};
    rec.output = {{"subtitles", subs_json(d.subtitles)}};
    return d;
  }

 private:
  std::uint64_t seed_ = 0;
  std::vector<std::array<int, 4>> rank_;  // per line and region: which exemplar
  std::vector<double> arousal_;
  LyricLanguage language_ = LyricLanguage::kUnknown;
};

}  // namespace

std::unique_ptr<SingCotBackend> make_offline_reasoner(std::uint64_t seed) { return std::make_unique<OfflineReasoner>(seed); }

}  // namespace t2s
