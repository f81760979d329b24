#pragma once
// Word-level tokenizer of the subtitle text encoder: the words of the motion-subtitle vocabulary
// (annotate/vocabulary.h) get their own ids, any other word one of `hash_buckets` hashed ids, so
// generated subtitles with unseen words (or lyric lines, variant lyrics-sub) still encode.
// Ids: 0 = padding, 1..V = vocabulary words, V+1..V+H = hash buckets. Thread-safe (immutable).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace t2s {

class SubtitleTokenizer {
 public:
  // The words of vocabulary_listing(), lowercased, sorted.
  static SubtitleTokenizer from_vocabulary(int hash_buckets);
  SubtitleTokenizer(std::vector<std::string> words, int hash_buckets);

  // Lowercased alphabetic words of `text` -> ids, truncated/padded with 0 to `max_tokens`.
  std::vector<std::int64_t> encode(std::string_view text, int max_tokens) const;
  // Number of ids including padding: 1 + V + H.
  int num_ids() const { return 1 + static_cast<int>(words_.size()) + hash_buckets_; }
  const std::vector<std::string>& words() const { return words_; }
  int hash_buckets() const { return hash_buckets_; }

 private:
  std::vector<std::string> words_;  // sorted
  int hash_buckets_;
};

}  // namespace t2s
