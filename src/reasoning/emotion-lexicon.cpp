#include "think2sing/reasoning/emotion-lexicon.h"

#include <cctype>
#include <cmath>
#include <string>
#include <unordered_map>
#include <vector>

namespace t2s {
namespace {

// Groups of words sharing one (valence, arousal) value. Written for think2sing from everyday
// English usage in song lyrics; not derived from any corpus or from the synthetic performer.
struct Group {
  double valence, arousal;
  const char* words;
};
const Group kGroups[] = {
    // elated, energetic joy
    {0.85, 0.85, "joy joyful happy happiness glad delight delighted ecstatic elated thrill thrilled excited exciting "
                 "celebrate celebration party dance dancing danced laugh laughing laughter cheer cheering hooray "
                 "wonderful fantastic amazing awesome brilliant bright shine shining shiny sparkle sparkling glow "
                 "glowing sunshine sunny fun play playing jump jumping sing singing alive wild free freedom fly flying "
                 "soar soaring high rejoice jubilant euphoria bliss blissful paradise party golden victory win winning"},
    // warm, calm positive
    {0.75, 0.3, "love loving lover beloved darling dear sweet sweetheart tender tenderly gentle gently soft softly "
                "warm warmth kiss kissing hug embrace hold holding cuddle caress honey baby angel heart hearts "
                "care caring cherish cherished adore adored calm peace peaceful quiet serene lullaby cradle rest "
                "comfort cozy safe home together close near mine yours smile smiling lovely beautiful beauty grace "
                "graceful kind kindness devotion forever always moonlight moon starlight stars rose roses petal"},
    // hopeful, uplifting
    {0.6, 0.55, "hope hopeful hoping dream dreams dreaming dreamer wish wishing believe belief faith pray prayer "
                "tomorrow someday future rise rising sunrise dawn morning new begin beginning start rebirth "
                "promise promised light heaven heavenly wings horizon journey road way find found believe "
                "strong strength brave courage stand standing overcome survive survivor healing heal heals "
                "grow growing bloom blooming spring rainbow chance shine believe trust bridge climb climbing reach"},
    // mildly positive
    {0.35, 0.4, "good fine nice okay well better best friend friends friendship easy true truth real pure clear "
                "sky blue green summer gold silver river ocean sea waves breeze wind flower flowers garden field "
                "fields meadow mountain valley song songs melody music tune rhythm sound voice stay remember "
                "remembering memory memories together thank thanks grateful blessed bless lucky proud pride"},
    // grief, sadness, low arousal
    {-0.75, 0.25, "sad sadness sorrow sorrowful grief grieve grieving mourn mourning tears tear teardrop teardrops "
                  "cry crying cried weep weeping wept alone lonely loneliness lonesome empty emptiness hollow lost "
                  "lose losing loss gone goodbye farewell miss missing missed broken heartbreak heartache ache "
                  "aching hurt hurting pain painful wound wounded blue grey gray cold colder rain raining rainy "
                  "dark darkness shadow shadows night tired weary fade fading faded die dying dead death grave "
                  "funeral regret regrets sorry apart away far distant forgotten forget nobody nothing never"},
    // despair, heavier
    {-0.85, 0.35, "despair hopeless helpless misery miserable suffer suffering agony torment drown drowning sink "
                  "sinking fall falling fell crumble crumbling shatter shattered ruin ruined bleed bleeding scar "
                  "scars wither withered abandoned betray betrayed betrayal cheat cheated lie lies liar doom"},
    // anger, high arousal
    {-0.7, 0.9, "angry anger rage raging furious fury mad hate hatred hating scream screaming shout shouting yell "
                "fight fighting fought war battle burn burning fire flames blaze explode explosion thunder storm "
                "stormy break breaking smash crash destroy destruction kill killing blood bloody boil boiling fist "
                "fists pound pounding punch strike revenge enemy enemies violent violence wrath fierce savage "
                "roar roaring riot rebel rebellion chains cage trapped slam kick tear rip bitter venom poison"},
    // fear, tension
    {-0.6, 0.75, "fear afraid scared scary terror terrified panic nervous anxious anxiety worry worried dread "
                 "danger dangerous threat haunt haunted ghost ghosts nightmare monster shiver shaking tremble "
                 "trembling run running escape hide hiding alarm warning wicked evil sin devil hell"},
    // mild negative, calm
    {-0.35, 0.35, "sigh sighing slow silence silent still grey shade dim gloomy gloom lonely wait waiting "
                  "waited yesterday old older ago past used once doubt doubts confused wrong mistake mistakes "
                  "hard heavy weight burden strange stranger wander wandering drift drifting fog mist winter autumn"},
    // excitement without clear valence (arousal only)
    {0.1, 0.8, "fast faster quick loud louder shake shaking rush rushing race racing spin spinning beat beating "
               "drum drums pulse electric power powerful energy rock rolling roll thunderous crazy wow move moving"},
};

const char* kNegators[] = {"not", "no", "never", "nothing", "nobody", "none", "without", "cannot", "cant", "dont",
                           "wont", "isnt", "aint", "wasnt", "didnt", "doesnt", "couldnt", "shouldnt", "nor"};

const std::unordered_map<std::string, Affect>& table() {
  static const auto t = [] {
    std::unordered_map<std::string, Affect> m;
    for (const auto& g : kGroups) {
      std::string w;
      for (const char* p = g.words;; ++p) {
        if (*p == ' ' || *p == '\0') {
          if (!w.empty()) m.try_emplace(w, Affect{g.valence, g.arousal, 1});
          w.clear();
          if (*p == '\0') break;
        } else {
          w += *p;
        }
      }
    }
    return m;
  }();
  return t;
}

bool is_negator(const std::string& w) {
  for (const char* n : kNegators)
    if (w == n) return true;
  return w.size() > 3 && w.compare(w.size() - 3, 3, "n't") == 0;
}

std::vector<std::string> words_of(std::string_view text) {
  std::vector<std::string> out;
  std::string w;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalpha(u) || c == '\'') {
      w += static_cast<char>(std::tolower(u));
    } else if (!w.empty()) {
      out.push_back(w);
      w.clear();
    }
  }
  if (!w.empty()) out.push_back(w);
  return out;
}

double level_value(const std::optional<Level>& l) {
  if (!l) return 0.5;
  return *l == Level::kLow ? 0.0 : *l == Level::kHigh ? 1.0 : 0.5;
}

}  // namespace

std::size_t lexicon_size() { return table().size(); }

std::optional<Affect> lexicon_affect(std::string_view word) {
  const auto& t = table();
  std::string w(word);
  if (auto it = t.find(w); it != t.end()) return it->second;
  // Fold simple inflections: -s, -es, -ed, -ing, -ly.
  for (const char* suffix : {"s", "es", "ed", "d", "ing", "ly"}) {
    const std::string s(suffix);
    if (w.size() > s.size() + 2 && w.compare(w.size() - s.size(), s.size(), s) == 0) {
      if (auto it = t.find(w.substr(0, w.size() - s.size())); it != t.end()) return it->second;
    }
  }
  return std::nullopt;
}

Affect lyric_affect(std::string_view text) {
  Affect sum;
  int negate_window = 0;
  for (std::string w : words_of(text)) {
    std::string bare;
    for (char c : w)
      if (c != '\'') bare += c;
    if (is_negator(w) || is_negator(bare)) {
      negate_window = 3;
      continue;
    }
    auto a = lexicon_affect(bare);
    if (a) {
      // Negation flips the valence and damps it ("not happy" is less negative than "sad").
      const double v = negate_window > 0 ? -0.6 * a->valence : a->valence;
      sum.valence += v;
      sum.arousal += a->arousal;
      ++sum.hits;
      negate_window = 0;
    } else if (negate_window > 0) {
      --negate_window;
    }
  }
  if (sum.hits > 0) {
    sum.valence /= sum.hits;
    sum.arousal /= sum.hits;
  }
  return sum;
}

double acoustic_arousal(const AcousticDescriptors& d) {
  return 0.45 * level_value(d.volume) + 0.25 * level_value(d.pitch) + 0.30 * level_value(d.rate);
}

Emotion classify_affect(const Affect& lyric, double arousal_acoustic, Affect* combined) {
  Affect c = lyric;
  // Without lyric cues the acoustic arousal decides alone; with them it is weighted 40 %.
  c.arousal = lyric.hits > 0 ? 0.6 * lyric.arousal + 0.4 * arousal_acoustic : arousal_acoustic;
  if (combined) *combined = c;
  if (lyric.hits == 0 || std::abs(c.valence) < 0.15) return Emotion::kNeutral;
  if (c.valence > 0.0) {
    if (c.valence < 0.45 || (c.arousal >= 0.45 && c.arousal < 0.55)) return Emotion::kHopeful;
    return c.arousal >= 0.55 ? Emotion::kJoyful : Emotion::kTender;
  }
  return c.arousal >= 0.55 ? Emotion::kAngry : Emotion::kSad;
}

}  // namespace t2s
