#pragma once
// The LLM backend of Sing-CoT: the four steps as prompts (templates in prompts/, one per step plus
// the system prompt) sent through an LlmClient; answers read tolerantly (extract_json_object).
// An answer that cannot be read becomes a "format" finding of step 4, so the next round's feedback
// names it. Not thread-safe.
#include <filesystem>
#include <memory>

#include "think2sing/reasoning/llm-client.h"
#include "think2sing/reasoning/sing-cot.h"

namespace t2s {

// $THINK2SING_PROMPTS, else the source tree's prompts/ folder.
std::filesystem::path default_prompts_dir();

// Fills {{name}} placeholders of a template (unknown names are left as they are).
std::string fill_template(std::string text, const std::vector<std::pair<std::string, std::string>>& values);

// Readers of the model's answers to steps 2/3 ({"subtitles": [...]}), 1 ({"song_emotion", "lines"})
// and 4's judgement ({"score", "pass", "problems"}). Tolerant of anything (any text, any JSON): an
// entry that cannot be used becomes a finding (step 2/3), keeps the lexicon's label (step 1), or is
// ignored (step 4); they never throw for the answer's content.
Draft read_subtitles_answer(const std::string& answer, const SingCotInput& in);
EmotionResult read_emotion_answer(const std::string& answer, const SingCotInput& in);
std::vector<Finding> read_judge_answer(const std::string& answer, const SingCotInput& in);

// `client` must outlive the backend. Throws InputError when a template is missing.
std::unique_ptr<SingCotBackend> make_llm_reasoner(LlmClient& client, const std::filesystem::path& prompts_dir = default_prompts_dir());

}  // namespace t2s
