#include "think2sing/lyrics/lyric-alignment.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "think2sing/lyrics/syllables.h"

namespace t2s {

std::vector<AlignedLine> align_lyrics(const std::vector<std::string>& texts, std::vector<Phrase> phrases,
                                      const AlignmentConfig& config) {
  std::vector<AlignedLine> lines;
  for (const auto& t : texts) {
    const int s = count_syllables(t);
    if (s > 0) lines.push_back({0.0, 0.0, t, s, -1, -1});
  }
  if (lines.empty() || phrases.empty()) return {};

  // Fewer phrases than lines: split the longest phrase in halves until there are enough.
  while (phrases.size() < lines.size()) {
    auto longest = std::max_element(phrases.begin(), phrases.end(),
                                    [](const Phrase& a, const Phrase& b) { return a.duration() < b.duration(); });
    const double mid = 0.5 * (longest->start + longest->end);
    const Phrase second{mid, longest->end};
    longest->end = mid;
    phrases.insert(longest + 1, second);
  }

  const int n = static_cast<int>(lines.size());
  const int m = static_cast<int>(phrases.size());
  double total_sung = 0.0;
  int total_syllables = 0;
  for (const auto& p : phrases) total_sung += p.duration();
  for (const auto& l : lines) total_syllables += l.syllables;
  const double seconds_per_syllable = total_sung / total_syllables;

  // prefix sums of sung time and of pauses between consecutive phrases
  std::vector<double> sung(m + 1, 0.0), pause(m, 0.0);
  for (int j = 0; j < m; ++j) sung[j + 1] = sung[j] + phrases[j].duration();
  for (int j = 1; j < m; ++j) pause[j] = pause[j - 1] + std::max(0.0, phrases[j].start - phrases[j - 1].end);

  // cost of line i taking phrases [a, b] (inclusive)
  auto line_cost = [&](int i, int a, int b) {
    const double d = sung[b + 1] - sung[a];
    const double expected = lines[i].syllables * seconds_per_syllable;
    const double z = std::log(d / expected) / config.duration_sigma;
    const double inner_pause = pause[b] - pause[a];
    return 0.5 * z * z + config.gap_cost_per_s * inner_pause;
  };
  auto skip = [&](int j) { return config.skip_cost + config.skip_cost_per_s * phrases[j].duration(); };

  // dp[i][j]: first i lines over the first j phrases, every phrase used or skipped.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> dp(n + 1, std::vector<double>(m + 1, kInf));
  std::vector<std::vector<int>> from(n + 1, std::vector<int>(m + 1, -2));  // -1: phrase j-1 skipped
  dp[0][0] = 0.0;
  for (int j = 1; j <= m; ++j) {
    dp[0][j] = dp[0][j - 1] + skip(j - 1);
    from[0][j] = -1;
  }
  for (int i = 1; i <= n; ++i) {
    for (int j = 1; j <= m; ++j) {
      double best = dp[i][j - 1] + skip(j - 1);
      int arg = -1;
      for (int k = j - 1; k >= std::max(0, j - config.max_phrases_per_line); --k) {
        if (dp[i - 1][k] == kInf) continue;
        const double c = dp[i - 1][k] + line_cost(i - 1, k, j - 1);
        if (c < best) {
          best = c;
          arg = k;
        }
      }
      dp[i][j] = best;
      from[i][j] = arg;
    }
  }
  // Backtrack from dp[n][m].
  for (int i = n, j = m; i > 0;) {
    const int k = from[i][j];
    if (k == -1) {
      --j;
      continue;
    }
    if (k < 0) break;  // unreachable: every line can take at least one phrase
    auto& line = lines[i - 1];
    line.first_phrase = k;
    line.last_phrase = j - 1;
    line.start = phrases[k].start;
    line.end = phrases[j - 1].end;
    --i;
    j = k;
  }
  return lines;
}

}  // namespace t2s
