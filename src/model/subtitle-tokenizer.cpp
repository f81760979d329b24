#include "think2sing/model/subtitle-tokenizer.h"

#include <algorithm>
#include <cctype>

#include "think2sing/annotate/vocabulary.h"

namespace t2s {
namespace {
std::vector<std::string> split_words(std::string_view text) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalpha(c) || c >= 0x80) {
      cur.push_back(static_cast<char>(std::tolower(c)));
    } else if (!cur.empty()) {
      out.push_back(std::move(cur));
      cur.clear();
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}
std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}
}  // namespace

SubtitleTokenizer SubtitleTokenizer::from_vocabulary(int hash_buckets) {
  std::vector<std::string> words;
  for (const std::string& line : vocabulary_listing())
    for (std::string& w : split_words(line)) words.push_back(std::move(w));
  return SubtitleTokenizer(std::move(words), hash_buckets);
}

SubtitleTokenizer::SubtitleTokenizer(std::vector<std::string> words, int hash_buckets)
    : words_(std::move(words)), hash_buckets_(std::max(1, hash_buckets)) {
  std::sort(words_.begin(), words_.end());
  words_.erase(std::unique(words_.begin(), words_.end()), words_.end());
}

std::vector<std::int64_t> SubtitleTokenizer::encode(std::string_view text, int max_tokens) const {
  std::vector<std::int64_t> ids(static_cast<std::size_t>(max_tokens), 0);
  std::size_t k = 0;
  for (const std::string& w : split_words(text)) {
    if (k >= ids.size()) break;
    auto it = std::lower_bound(words_.begin(), words_.end(), w);
    if (it != words_.end() && *it == w)
      ids[k++] = 1 + (it - words_.begin());
    else
      ids[k++] = 1 + static_cast<std::int64_t>(words_.size()) + static_cast<std::int64_t>(fnv1a(w) % hash_buckets_);
  }
  return ids;
}

}  // namespace t2s
