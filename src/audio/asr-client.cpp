#include "think2sing/audio/asr-client.h"

#include <fmt/format.h>

// Debian's cpp-httplib is a compiled library built with OpenSSL, zlib and brotli: its header
// must see the same CPPHTTPLIB_* definitions (from `pkg-config cpp-httplib`) or the ABI differs.
// Without them the client is left out and transcribe_audio says so.
#if defined(CPPHTTPLIB_OPENSSL_SUPPORT)
#define T2S_HAVE_HTTP_CLIENT 1
#include <httplib.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "think2sing/audio/audio-decoder.h"
#include "think2sing/audio/resampler.h"
#include "think2sing/core/error.h"
#include "think2sing/core/log.h"

namespace t2s {
namespace {

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// Splits "http://host:port/prefix" into "http://host:port" and "/prefix" (without trailing '/').
[[maybe_unused]] std::pair<std::string, std::string> split_url(const std::string& url) {
  const std::size_t scheme = url.rfind("http://", 0) == 0 ? 7 : url.rfind("https://", 0) == 0 ? 8 : 0;
  if (scheme == 0) throw UserError(fmt::format("--asr-url '{}': expected an http:// or https:// URL", url));
  const auto slash = url.find('/', scheme);
  std::string base = slash == std::string::npos ? url : url.substr(0, slash);
  std::string path = slash == std::string::npos ? "" : url.substr(slash);
  while (!path.empty() && path.back() == '/') path.pop_back();
  return {base, path};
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
    std::string text = s["text"].get<std::string>();
    const auto b = text.find_first_not_of(" \t\r\n");
    const auto e = text.find_last_not_of(" \t\r\n");
    line.text = b == std::string::npos ? "" : text.substr(b, e - b + 1);
    if (!line.text.empty()) lyrics.lines.push_back(std::move(line));
  }
  std::stable_sort(lyrics.lines.begin(), lyrics.lines.end(),
                   [](const LyricLine& a, const LyricLine& b) { return a.start < b.start; });
  return lyrics;
}

#if !defined(T2S_HAVE_HTTP_CLIENT)
TimedLyrics transcribe_audio(const std::filesystem::path&, const AsrConfig&) {
  throw NotImplementedError("--asr-url (this build is not linked with cpp-httplib)");
}
#else
TimedLyrics transcribe_audio(const std::filesystem::path& audio, const AsrConfig& config) {
  const auto [base, prefix] = split_url(config.url);
  const std::string path =
      (prefix.size() >= 3 && prefix.compare(prefix.size() - 3, 3, "/v1") == 0 ? prefix : prefix + "/v1") +
      "/audio/transcriptions";
  const std::string wav = encode_wav16k(audio);
  httplib::MultipartFormDataItems items = {
      {"file", wav, audio.stem().string() + ".wav", "audio/wav"},
      {"model", config.model, "", ""},
      {"response_format", "verbose_json", "", ""},
      {"temperature", "0", "", ""},
  };
  if (!config.language.empty()) items.push_back({"language", config.language, "", ""});
  httplib::Client client(base);
  const auto seconds = static_cast<time_t>(config.timeout_s);
  client.set_connection_timeout(10, 0);
  client.set_read_timeout(seconds, 0);
  client.set_write_timeout(seconds, 0);
  httplib::Headers headers;
  if (!config.api_key.empty()) headers.emplace("Authorization", "Bearer " + config.api_key);
  log_info("transcribing '{}' with {}{}", audio.string(), base, path);
  const auto res = client.Post(path, headers, items);
  if (!res) {
    throw UserError(fmt::format("cannot reach the transcription server {}: {}", base, httplib::to_string(res.error())));
  }
  if (res->status != 200) {
    std::string message = res->body.substr(0, 300);
    try {
      const auto j = nlohmann::json::parse(res->body);
      if (j.contains("error") && j["error"].is_object() && j["error"].contains("message")) {
        message = j["error"]["message"].get<std::string>();
      }
    } catch (const std::exception&) {
    }
    throw UserError(fmt::format("transcription server {}{} answered HTTP {}: {}", base, path, res->status, message));
  }
  return parse_transcription(res->body, base + path);
}
#endif

}  // namespace t2s
