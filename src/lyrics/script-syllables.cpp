#include "script-syllables.h"

#include <algorithm>

namespace t2s::detail {
namespace {

bool in(char32_t c, char32_t first, char32_t last) { return c >= first && c <= last; }

bool is_small_kana(char32_t c) {
  switch (c) {
    case U'ぁ': case U'ぃ': case U'ぅ': case U'ぇ': case U'ぉ': case U'っ': case U'ゃ': case U'ゅ':
    case U'ょ': case U'ゎ': case U'ゕ': case U'ゖ': case U'ァ': case U'ィ': case U'ゥ': case U'ェ':
    case U'ォ': case U'ッ': case U'ャ': case U'ュ': case U'ョ': case U'ヮ': case U'ヵ': case U'ヶ':
      return true;
    default:
      return in(c, 0x31F0, 0x31FF) || in(c, 0xFF67, 0xFF6F);  // small katakana, half-width
  }
}

// Kana that extend the mora before them: small kana, the long-vowel mark, voicing marks.
bool joins_previous_kana(char32_t c) {
  return is_small_kana(c) || c == U'ー' || c == 0xFF70 || in(c, 0x3099, 0x309C) || c == 0xFF9E || c == 0xFF9F;
}

bool is_cyrillic_vowel(char32_t c) {
  const std::u32string_view vowels = U"аеёиоуыэюяіїєАЕЁИОУЫЭЮЯІЇЄ";
  return vowels.find(c) != std::u32string_view::npos;
}

bool is_greek_vowel(char32_t c) {
  const std::u32string_view vowels = U"αεηιουωάέήίόύώϊϋΐΰΑΕΗΙΟΥΩΆΈΉΊΌΎΏΪΫ";
  if (vowels.find(c) != std::u32string_view::npos) return true;
  // Greek Extended is vowels with breathings and accents, save rho and the spacing marks.
  return in(c, 0x1F00, 0x1FFF) && c != 0x1FE4 && c != 0x1FE5 && c != 0x1FEC && !in(c, 0x1FBD, 0x1FC1) &&
         !in(c, 0x1FCD, 0x1FCF) && !in(c, 0x1FDD, 0x1FDF) && !in(c, 0x1FED, 0x1FEF) && !in(c, 0x1FFD, 0x1FFE);
}

}  // namespace

bool is_latin_vowel(char32_t c) {
  if (in(c, 0xC0, 0xFF)) {
    const std::u32string_view vowels = U"ÀÁÂÃÄÅÆÈÉÊËÌÍÎÏÒÓÔÕÖØÙÚÛÜÝàáâãäåæèéêëìíîïòóôõöøùúûüýÿ";
    return vowels.find(c) != std::u32string_view::npos;
  }
  return in(c, 0x100, 0x105) || in(c, 0x112, 0x11B) || in(c, 0x128, 0x131) || in(c, 0x14C, 0x153) ||
         in(c, 0x168, 0x173) || in(c, 0x176, 0x178) || in(c, 0x1EA0, 0x1EF9);  // ... Vietnamese
}

Script script_of(char32_t c) {
  if (c == U'\'' || c == 0x2019) return Script::kApostrophe;
  if (c < 0x80) {
    if ((c >= U'a' && c <= U'z') || (c >= U'A' && c <= U'Z')) return Script::kLatin;
    if (c >= U'0' && c <= U'9') return Script::kDigit;
    return Script::kSeparator;
  }
  if (in(c, 0x80, 0xBF) || c == 0xD7 || c == 0xF7) return Script::kSeparator;
  if (in(c, 0xC0, 0x24F) || in(c, 0x1E00, 0x1EFF)) return Script::kLatin;
  if (in(c, 0x300, 0x36F) || in(c, 0x1AB0, 0x1AFF) || in(c, 0x1DC0, 0x1DFF) || in(c, 0x20D0, 0x20FF) ||
      in(c, 0xFE20, 0xFE2F))
    return Script::kMark;
  if (in(c, 0x370, 0x3FF) || in(c, 0x1F00, 0x1FFF)) return c == 0x37E || c == 0x387 ? Script::kSeparator : Script::kGreek;
  if (in(c, 0x400, 0x52F)) return in(c, 0x483, 0x489) ? Script::kMark : Script::kCyrillic;
  if (in(c, 0x591, 0x5C7) || in(c, 0x610, 0x61A) || in(c, 0x64B, 0x65F) || c == 0x670) return Script::kMark;
  if (in(c, 0x900, 0xD7F)) return Script::kIndic;
  if (in(c, 0x2000, 0x2BFF) || in(c, 0x3000, 0x3004) || in(c, 0x3007, 0x303F) || in(c, 0xFE30, 0xFE4F) ||
      in(c, 0xFF00, 0xFF0F) || in(c, 0xFF1A, 0xFF20) || in(c, 0xFF3B, 0xFF40) || in(c, 0xFF5B, 0xFF65) ||
      in(c, 0x1F000, 0x1FAFF) || c == 0x30FB || c == 0xFFFD || in(c, 0xFE00, 0xFE0F))
    return Script::kSeparator;  // punctuation, symbols, CJK punctuation, the kana middle dot, emoji
  if (in(c, 0x3041, 0x309F) || in(c, 0x30A0, 0x30FF) || in(c, 0x31F0, 0x31FF) || in(c, 0xFF66, 0xFF9F))
    return Script::kKana;
  if (in(c, 0x4E00, 0x9FFF) || in(c, 0x3400, 0x4DBF) || in(c, 0xF900, 0xFAFF) || in(c, 0x20000, 0x2FFFF) ||
      c == 0x3005 || c == 0x3006)
    return Script::kHan;
  if (in(c, 0xAC00, 0xD7A3) || in(c, 0x1100, 0x11FF) || in(c, 0x3130, 0x318F)) return Script::kHangul;
  if (in(c, 0xFF10, 0xFF19)) return Script::kDigit;
  return Script::kOther;
}

int count_script_units(std::u32string_view run, Script script, bool japanese) {
  int units = 0;
  int letters = 0;
  bool previous_vowel = false;
  for (std::size_t i = 0; i < run.size(); ++i) {
    const char32_t c = run[i];
    if (script_of(c) == Script::kMark) continue;
    switch (script_of(c)) {
      case Script::kKana:
        if (!joins_previous_kana(c) || units == 0) ++units;
        break;
      case Script::kHan:
        units += japanese ? 2 : 1;
        break;
      case Script::kHangul:
        // Blocks are syllables; of the loose jamo, count the vowels.
        if (in(c, 0xAC00, 0xD7A3) || in(c, 0x1161, 0x1175) || in(c, 0x314F, 0x3163)) ++units;
        break;
      case Script::kCyrillic:
        units += is_cyrillic_vowel(c);
        ++letters;
        break;
      case Script::kGreek: {
        const bool v = is_greek_vowel(c);
        units += v && !previous_vowel;
        previous_vowel = v;
        ++letters;
        break;
      }
      case Script::kIndic: {
        // Each 128-point Indic block: 0x04-0x14 and 0x60-0x61 vowels, 0x15-0x39 and 0x58-0x5F
        // consonants, 0x4D the virama that silences the consonant before it.
        const char32_t o = c & 0x7F;
        const bool letter = in(o, 0x04, 0x39) || in(o, 0x58, 0x61);
        const bool silenced = i + 1 < run.size() && (run[i + 1] & 0x7F) == 0x4D && in(run[i + 1], 0x900, 0xD7F);
        units += letter && !silenced;
        break;
      }
      default:
        ++letters;
        break;
    }
  }
  // A Cyrillic or Greek word without a vowel is a clitic ("в", "σ'"): no syllable of its own.
  if (script == Script::kOther) return (letters + 1) / 2;
  return units;
}

}  // namespace t2s::detail
