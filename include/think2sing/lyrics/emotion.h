#pragma once
// The emotion labels of lyric lines and songs (Sing-CoT step 1, Lyrics2Emo; the synthetic
// corpus' per-line emotion).
#include <optional>
#include <string_view>

namespace t2s {

enum class Emotion { kJoyful, kSad, kAngry, kTender, kHopeful, kNeutral };
inline constexpr Emotion kAllEmotions[] = {Emotion::kJoyful, Emotion::kSad,     Emotion::kAngry,
                                           Emotion::kTender, Emotion::kHopeful, Emotion::kNeutral};

std::string_view emotion_name(Emotion e);                  // "joyful", "sad", ...
std::optional<Emotion> parse_emotion(std::string_view name);  // case-insensitive

}  // namespace t2s
