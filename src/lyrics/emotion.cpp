#include "think2sing/lyrics/emotion.h"

#include <algorithm>
#include <string>

namespace t2s {

std::string_view emotion_name(Emotion e) {
  switch (e) {
    case Emotion::kJoyful: return "joyful";
    case Emotion::kSad: return "sad";
    case Emotion::kAngry: return "angry";
    case Emotion::kTender: return "tender";
    case Emotion::kHopeful: return "hopeful";
    case Emotion::kNeutral: return "neutral";
  }
  return "neutral";
}

std::optional<Emotion> parse_emotion(std::string_view name) {
  std::string n(name);
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (Emotion e : kAllEmotions)
    if (emotion_name(e) == n) return e;
  return std::nullopt;
}

}  // namespace t2s
