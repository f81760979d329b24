#include "think2sing/audio/asr-client.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <nlohmann/json.hpp>

#include "think2sing/audio/audio-decoder.h"
#include "think2sing/audio/resampler.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"
#include "think2sing/io/http-post.h"
#include "think2sing/io/text-file.h"

namespace t2s {
namespace {

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

}  // namespace

std::string encode_wav16k(const std::filesystem::path& audio) {
  AudioDecoder decoder(audio);
  Resampler resampler(decoder.info().sample_rate, kAnalysisSampleRate);
  std::string pcm;
  std::vector<float> block, out;
  bool more = true;
  while (more) {
    more = decoder.read_mono(block);
    out.clear();
    resampler.process(block, !more, out);
    for (float x : out) {
      put<std::int16_t>(pcm, static_cast<std::int16_t>(std::lround(std::clamp(x, -1.0f, 1.0f) * 32767.0f)));
    }
  }
  std::string wav = "RIFF";
  put<std::uint32_t>(wav, static_cast<std::uint32_t>(36 + pcm.size()));
  wav += "WAVEfmt ";
  put<std::uint32_t>(wav, 16);
  put<std::uint16_t>(wav, 1);  // PCM
  put<std::uint16_t>(wav, 1);  // mono
  put<std::uint32_t>(wav, kAnalysisSampleRate);
  put<std::uint32_t>(wav, kAnalysisSampleRate * 2);
  put<std::uint16_t>(wav, 2);
  put<std::uint16_t>(wav, 16);
  wav += "data";
  put<std::uint32_t>(wav, static_cast<std::uint32_t>(pcm.size()));
  return wav + pcm;
}

namespace {

std::string trimmed(const std::string& text) {
  const auto b = text.find_first_not_of(" \t\r\n");
  const auto e = text.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : text.substr(b, e - b + 1);
}

// A verbose_json word list ({"word" or "text", "start", "end"} each, seconds) into `out`. A
// segment's words are whisper's tokens (`tokens`): one that does not start with a space continues
// the word before it (" Dai", "sy", "," is the word "Daisy,"), which is how the lyrics' own words
// are split. OpenAI's top-level list holds whole words.
void add_words(const nlohmann::json& words, const std::string& source, bool tokens, std::vector<LyricWord>* out) {
  if (!words.is_array()) throw UserError(source + ": a transcription's \"words\" is not a list");
  for (const auto& w : words) {
    const char* key = w.is_object() && w.contains("word") ? "word" : "text";
    if (!w.is_object() || !w.contains(key) || !w[key].is_string() || !w.contains("start") || !w.contains("end") ||
        !w["start"].is_number() || !w["end"].is_number()) {
      throw UserError(source + ": a transcription word lacks numeric start/end or its text");
    }
    const std::string token = w[key].get<std::string>();
    if (token.rfind("[_", 0) == 0 || token.rfind("<|", 0) == 0) continue;  // whisper's special tokens
    const double start = std::max(0.0, w["start"].get<double>()), end = std::max(start, w["end"].get<double>());
    const bool continues = tokens && !out->empty() && !token.empty() && token.find_first_of(" \t") != 0;
    if (continues) {
      out->back().text += trimmed(token);
      out->back().end = std::max(out->back().end, end);
    } else if (!trimmed(token).empty()) {
      out->push_back({start, end, trimmed(token)});
    }
  }
}

}  // namespace

TimedLyrics parse_transcription(const std::string& body, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(body);
  } catch (const nlohmann::json::parse_error& e) {
    throw UserError(fmt::format("{}: the transcription is not valid JSON: {}", source, e.what()));
  }
  if (!j.is_object() || !j.contains("segments") || !j["segments"].is_array()) {
    throw UserError(source + ": the transcription has no \"segments\" (was response_format=verbose_json honoured?)");
  }
  TimedLyrics lyrics;
  lyrics.format = LyricsFormat::kSrt;
  for (const auto& s : j["segments"]) {
    if (!s.is_object() || !s.contains("start") || !s.contains("end") || !s.contains("text") ||
        !s["start"].is_number() || !s["end"].is_number() || !s["text"].is_string()) {
      throw UserError(source + ": a transcription segment lacks numeric start/end or text");
    }
    LyricLine line;
    line.start = std::max(0.0, s["start"].get<double>());
    line.end = std::max(line.start, s["end"].get<double>());
    line.text = trimmed(s["text"].get<std::string>());
    if (s.contains("words")) add_words(s["words"], source, true, &line.words);
    if (!line.text.empty()) lyrics.lines.push_back(std::move(line));
  }
  // OpenAI's timestamp_granularities[]=word: one top-level list; each word goes to the segment
  // holding its middle, for segments that came without their own.
  if (j.contains("words")) {
    std::vector<LyricWord> all;
    add_words(j["words"], source, false, &all);
    for (LyricLine& line : lyrics.lines) {
      if (!line.words.empty()) continue;
      for (const LyricWord& w : all) {
        const double mid = 0.5 * (w.start + w.end);
        if (mid >= line.start && mid < std::max(line.end, line.start + 1e-3)) line.words.push_back(w);
      }
    }
  }
  std::stable_sort(lyrics.lines.begin(), lyrics.lines.end(),
                   [](const LyricLine& a, const LyricLine& b) { return a.start < b.start; });
  return lyrics;
}

TimedLyrics transcribe_audio(const std::filesystem::path& audio, const AsrConfig& config) {
  const auto [base, prefix] = split_http_url(config.url, "--asr-url");
  if (!http_client_built()) throw NotImplementedError("--asr-url (this build is not linked with cpp-httplib)");
  HttpPost post;
  post.base = base;
  post.path = (prefix.size() >= 3 && prefix.compare(prefix.size() - 3, 3, "/v1") == 0 ? prefix : prefix + "/v1") +
              "/audio/transcriptions";
  {
    std::vector<FormField> fields = {
        {"file", encode_wav16k(audio), audio.stem().string() + ".wav", "audio/wav"},
        {"model", config.model, "", ""},
        {"response_format", "verbose_json", "", ""},
        {"timestamp_granularities[]", "word", "", ""},  // OpenAI's word times (whisper.cpp's come per segment)
        {"timestamp_granularities[]", "segment", "", ""},
        {"temperature", "0", "", ""},
    };
    if (!config.language.empty()) fields.push_back({"language", config.language, "", ""});
    post.body = multipart_form(fields, post.content_type);
  }  // the WAV lives on in the body only
  if (!config.api_key.empty()) post.headers.emplace_back("Authorization", "Bearer " + config.api_key);
  const std::string path = post.path;
  log_info("transcribing '{}' with {}{}", audio.string(), base, path);
  // The deadline covers the exchange (connect, upload, answer), not the decoding before it.
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config.timeout_s));
  const HttpAnswer res = http_post(std::move(post), deadline, config.timeout_s, kMaxTranscriptionBytes);
  if (res.outcome == HttpAnswer::Outcome::kDeadline) {
    throw UserError(fmt::format("transcription server {}: no whole answer within --asr-timeout {:.0f} s", base, config.timeout_s));
  }
  if (res.outcome != HttpAnswer::Outcome::kAnswered) {
    throw UserError(fmt::format("cannot reach the transcription server {}: {}", base, res.problem));
  }
  if (res.status != 200) {
    std::string message = utf8_excerpt(res.body, 300);
    try {
      const auto j = nlohmann::json::parse(res.body);
      if (j.contains("error") && j["error"].is_object() && j["error"].contains("message") && j["error"]["message"].is_string()) {
        message = utf8_excerpt(j["error"]["message"].get<std::string>(), 300);
      }
    } catch (const std::exception&) {
    }
    throw UserError(fmt::format("transcription server {}{} answered HTTP {}: {}", base, path, res.status, message));
  }
  return parse_transcription(res.body, base + path);
}

}  // namespace t2s
