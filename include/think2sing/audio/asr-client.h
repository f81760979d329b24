#pragma once
// Client of an OpenAI-compatible transcription endpoint (`POST /v1/audio/transcriptions`,
// multipart upload, response_format=verbose_json), as served by whisper.cpp's server,
// faster-whisper servers and OpenAI. The audio is sent as 16 kHz mono 16-bit WAV, whatever
// the input format. The request is io/http-post.h's, as the LLM client's: `timeout_s` bounds the
// whole exchange (connect, upload, answer) and the answer is capped at kMaxTranscriptionBytes.
//
// Thread-safe (no shared state).
#include <cstddef>
#include <filesystem>
#include <string>

#include "think2sing/lyrics/timed-lyrics.h"

namespace t2s {

struct AsrConfig {
  std::string url;             // base URL, e.g. "http://127.0.0.1:8080" (with or without /v1)
  std::string model = "whisper-1";
  std::string api_key;         // sent as "Authorization: Bearer ..." when non-empty
  std::string language;        // ISO-639-1 hint, empty = auto
  double timeout_s = 300.0;    // the whole request, answer included (--asr-timeout)
};

inline constexpr std::size_t kMaxTranscriptionBytes = 16u << 20;  // a 3-hour song's verbose_json is ~2 MB

// Transcribes `audio` and returns its segments as timed lines (format kSrt, sorted by start), with
// their words' times when the server gives them: per segment (`segments[].words`, whisper.cpp's
// server and openai-whisper; tokens without a leading space continue the word before, special
// tokens are dropped) or in one top-level `words` list (OpenAI's timestamp_granularities[]=word,
// which the request asks for). Word times make the lyrics' phonemes follow the words
// (lyrics/phoneme-timing.h), as an enhanced LRC does.
// Throws UserError when the URL is not http(s)://, the server cannot be reached, answers with an
// HTTP error (its message is quoted) or with JSON that has no segments; InputError for the audio.
TimedLyrics transcribe_audio(const std::filesystem::path& audio, const AsrConfig& config);

// Parses a verbose_json transcription body (exposed for tests). Throws UserError on bad JSON.
TimedLyrics parse_transcription(const std::string& body, const std::string& source);

// 16 kHz mono 16-bit PCM WAV bytes of any readable audio file (decoded and resampled).
std::string encode_wav16k(const std::filesystem::path& audio);

}  // namespace t2s
