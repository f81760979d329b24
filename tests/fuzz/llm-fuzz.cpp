// libFuzzer target: a model's answer to Sing-CoT (reasoning/llm-client.h, llm-reasoner.h): the JSON
// extraction, the readers of each step's answer, then step 4's deterministic checks and repair on
// what was read, and the trace entry a finding becomes. Answers arrive as JSON strings, so only
// valid UTF-8 is tried. Nothing here may throw: an unusable answer is a finding for the next round.
#include <nlohmann/json.hpp>

#include "fuzz-support.h"
#include "think2sing/io/text-file.h"
#include "think2sing/reasoning/llm-client.h"
#include "think2sing/reasoning/llm-reasoner.h"
#include "think2sing/reasoning/sing-cot.h"

using namespace t2s;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string answer(fuzz::as_text(data, size));
  if (find_invalid_utf8(answer)) return 0;
  (void)extract_json_object(answer);
  SingCotInput in;
  in.duration = 7.0;
  AnalyzedLine a, b;
  a.start = 0.5, a.end = 3.0, a.text = "i am so happy tonight";
  b.start = 3.5, b.end = 6.0, b.text = "dance with me";
  in.lines = {a, b};
  const EmotionResult emo = read_emotion_answer(answer, in);
  if (emo.lines.size() != in.lines.size()) __builtin_trap();
  const Draft d = read_subtitles_answer(answer, in);
  const auto judged = read_judge_answer(answer, in);
  ValidationRules rules;
  rules.duration = in.duration;
  nlohmann::json trace = nlohmann::json::array();
  for (const auto& f : check_subtitles(in, d.subtitles, rules)) trace.push_back(f.message);
  for (const auto& f : d.findings) trace.push_back(f.message);
  for (const auto& f : judged) trace.push_back(f.message);
  (void)trace.dump();  // the trace and the next prompt must be valid UTF-8 JSON
  (void)repair_subtitles(d.subtitles, rules);
  return 0;
}
