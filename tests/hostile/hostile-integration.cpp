// Issue 11: no input may crash think2sing or lose a user's work. Every case below makes a bad input
// at test time (nothing big lives in git), runs the real binary on it under a time limit and asserts:
// no signal, the expected exit code, for exit 2 exactly one `error:` line on stderr naming the
// problem and an output directory without any file; for a documented valid result (exit 0) outputs
// that read back whole and no temporary file; peak memory under a bound. The case table is the
// manifest: docs/RELIABILITY.md lists it with the outcomes.
#include <gtest/gtest.h>

// Eigen first (glb-reader.h): httplib.h's macros break its templates.
#include "../export/avatar-fixtures.h"
#include "../export/glb-reader.h"

#include <httplib.h>
#include <zlib.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "hostile-run.h"
#include "output-check.h"
#include "test-support.h"
#include "think2sing/head/builtin-head.h"
#include "think2sing/io/npy.h"
#include "think2sing/io/zip.h"
#include "think2sing/subtitles/motion-subtitle.h"

namespace t2s {
namespace {

namespace fs = std::filesystem;
using Bytes = std::string;

// Peak resident memory a hostile input may cost (the 3-hour file needs ~0.45 GB).
constexpr long kMaxRssKb = 3L << 20;  // 3 GiB

// ---------------------------------------------------------------- input makers

void put_u16(Bytes& b, unsigned v) { b += char(v & 0xff), b += char((v >> 8) & 0xff); }
void put_u32(Bytes& b, std::uint32_t v) { put_u16(b, v & 0xffff), put_u16(b, v >> 16); }

// A RIFF/WAVE header; `data_bytes` is what the header claims (it may lie).
Bytes wav_header(int rate, int channels, int bits, int format, std::uint32_t data_bytes) {
  Bytes b = "RIFF";
  put_u32(b, 36 + data_bytes);
  b += "WAVEfmt ";
  put_u32(b, 16);
  put_u16(b, static_cast<unsigned>(format));
  put_u16(b, static_cast<unsigned>(channels));
  put_u32(b, static_cast<std::uint32_t>(rate));
  put_u32(b, static_cast<std::uint32_t>(rate * channels * bits / 8));
  put_u16(b, static_cast<unsigned>(channels * bits / 8));
  put_u16(b, static_cast<unsigned>(bits));
  b += "data";
  put_u32(b, data_bytes);
  return b;
}

Bytes pcm16_wav(const std::vector<float>& x, int rate = 16000, int channels = 1) {
  Bytes b = wav_header(rate, channels, 16, 1, static_cast<std::uint32_t>(x.size() * 2));
  for (float v : x) {
    const auto s = static_cast<std::int16_t>(std::lround(std::clamp(v, -1.0f, 1.0f) * 32767.0f));
    put_u16(b, static_cast<std::uint16_t>(s));
  }
  return b;
}

Bytes float_wav(const std::vector<float>& x, int rate = 16000) {
  Bytes b = wav_header(rate, 1, 32, 3, static_cast<std::uint32_t>(x.size() * 4));
  b.append(reinterpret_cast<const char*>(x.data()), x.size() * 4);
  return b;
}

std::vector<float> tone(double seconds, int rate = 16000) {
  std::vector<float> x(static_cast<std::size_t>(seconds * rate));
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.3f * std::sin(2.0 * M_PI * 220.0 * static_cast<double>(i) / rate);
  return x;
}

void write(const fs::path& p, const Bytes& b) { test::write_file(p, b); }

// A 3-second tone at d/ok.wav and two timed lyric lines at d/ok.lrc.
void base_song(const fs::path& d) {
  write(d / "ok.wav", pcm16_wav(tone(3.0)));
  write(d / "ok.lrc", "[00:00.20]i am so happy tonight\n[00:01.60]dance with me\n[00:02.90]\n");
}

// Converts d/ok.wav with ffmpeg (in scripts/setup.sh) to d/ok.EXT.
void ffmpeg_convert(const fs::path& d, const std::string& ext) {
  auto r = test::run_command("ffmpeg -nostdin -loglevel error -y -i " + (d / "ok.wav").string() + " " + (d / ("ok." + ext)).string());
  if (r.exit_code != 0) throw std::runtime_error("ffmpeg failed: " + r.output);
}

Bytes head_bytes(const fs::path& p, std::size_t n) { return test::read_file(p).substr(0, n); }

// The arrays of a valid motion file for the built-in head: T frames.
std::map<std::string, NpyArray> motion_arrays(std::size_t frames = 30) {
  static const auto head = make_builtin_head();
  const std::size_t e = head->num_expressions();
  std::vector<float> expr(frames * e), jaw(frames * 3), pose(frames * 3, 0.0f);
  for (std::size_t i = 0; i < expr.size(); ++i) expr[i] = 0.2f * std::sin(0.1f * static_cast<float>(i));
  for (std::size_t i = 0; i < jaw.size(); ++i) jaw[i] = i % 3 == 0 ? 0.1f * std::sin(0.3f * static_cast<float>(i)) : 0.0f;
  std::map<std::string, NpyArray> a;
  a["expression"] = npy_float32({frames, e}, expr);
  a["jaw_pose"] = npy_float32({frames, 3}, jaw);
  a["neck_pose"] = npy_float32({frames, 3}, pose);
  a["global_pose"] = npy_float32({frames, 3}, pose);
  a["fps"] = npy_float32_scalar(30.0f);
  a["head_model"] = npy_unicode({"t2s-head-v1"}, true);
  a["expression_names"] = npy_unicode(head->expression_names(), false);
  return a;
}

Bytes npz_bytes(const std::map<std::string, NpyArray>& arrays, bool compress = false) {
  ZipWriter z;
  for (const auto& [k, v] : arrays) z.add(k + ".npy", serialize_npy(v), compress);
  return z.finish();
}

// An .npy member with a hand-written header (to lie about dtype or shape).
Bytes raw_npy(const std::string& dict, const Bytes& payload) {
  std::string header = dict;
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  Bytes b("\x93NUMPY\x01\x00", 8);
  put_u16(b, static_cast<unsigned>(header.size()));
  return b + header + payload;
}

// Motion arrays as npz bytes with one member replaced by raw .npy bytes.
Bytes motion_with_raw(const std::string& key, const Bytes& npy) {
  ZipWriter z;
  for (const auto& [k, v] : motion_arrays()) z.add(k + ".npy", k == key ? npy : serialize_npy(v));
  if (!motion_arrays().count(key)) z.add(key + ".npy", npy);
  return z.finish();
}

std::map<std::string, NpyArray> without(std::map<std::string, NpyArray> a, const std::string& key) {
  a.erase(key);
  return a;
}

// Overwrites the uncompressed-size fields (local header and central directory) of every member.
Bytes lie_about_sizes(Bytes zip, std::uint32_t size) {
  for (std::size_t at = 0; (at = zip.find("PK\x03\x04", at)) != Bytes::npos; at += 4) std::memcpy(&zip[at + 22], &size, 4);
  for (std::size_t at = 0; (at = zip.find("PK\x01\x02", at)) != Bytes::npos; at += 4) std::memcpy(&zip[at + 24], &size, 4);
  return zip;
}

// A deflated member whose payload is a valid .npy header followed by `zeros` zero bytes,
// streamed through zlib so that the test never holds the inflated bytes.
Bytes deflated_bomb(std::uint64_t zeros) {
  const Bytes head = raw_npy("{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(zeros / 4) + ", 1), }", "");
  z_stream zs{};
  deflateInit2(&zs, 9, Z_DEFLATED, -MAX_WBITS, 9, Z_DEFAULT_STRATEGY);
  Bytes out, chunk(1 << 20, '\0'), buf(1 << 16, '\0');
  uLong crc = crc32(0L, Z_NULL, 0);
  auto feed = [&](const Bytes& in, std::size_t n, int flush) {
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    zs.avail_in = static_cast<uInt>(n);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(in.data()), static_cast<uInt>(n));
    do {
      zs.next_out = reinterpret_cast<Bytef*>(buf.data());
      zs.avail_out = static_cast<uInt>(buf.size());
      deflate(&zs, flush);
      out.append(buf.data(), buf.size() - zs.avail_out);
    } while (zs.avail_out == 0);
  };
  feed(head, head.size(), Z_NO_FLUSH);
  for (std::uint64_t left = zeros; left > 0;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(left, chunk.size()));
    left -= n;
    feed(chunk, n, left == 0 ? Z_FINISH : Z_NO_FLUSH);
  }
  deflateEnd(&zs);
  const std::uint64_t total = head.size() + zeros;
  // local header, data, central directory, end record (sizes as zip32; the caller may lie with them)
  const std::string name = "expression.npy";
  auto header = [&](bool central) {
    Bytes h = central ? Bytes("PK\x01\x02", 4) : Bytes("PK\x03\x04", 4);
    if (central) put_u16(h, 20);
    put_u16(h, 20), put_u16(h, 0), put_u16(h, 8), put_u16(h, 0), put_u16(h, 0x21);
    put_u32(h, static_cast<std::uint32_t>(crc));
    put_u32(h, static_cast<std::uint32_t>(out.size()));
    put_u32(h, static_cast<std::uint32_t>(std::min<std::uint64_t>(total, 0xfffffffeu)));
    put_u16(h, static_cast<unsigned>(name.size())), put_u16(h, 0);
    if (central) put_u16(h, 0), put_u16(h, 0), put_u16(h, 0), put_u32(h, 0), put_u32(h, 0);
    return h + name;
  };
  Bytes zip = header(false) + out;
  const auto cd_at = zip.size();
  zip += header(true);
  const auto cd_size = zip.size() - cd_at;
  Bytes end("PK\x05\x06", 4);
  put_u16(end, 0), put_u16(end, 0), put_u16(end, 1), put_u16(end, 1);
  put_u32(end, static_cast<std::uint32_t>(cd_size)), put_u32(end, static_cast<std::uint32_t>(cd_at)), put_u16(end, 0);
  return zip + end;
}

// The embedded default model's checkpoint, its header changed by `edit`, re-written with a valid CRC.
void edited_checkpoint(const fs::path& out, const std::function<void(CheckpointFile&)>& edit) {
  CheckpointFile f = read_checkpoint_file(fs::path(T2S_SOURCE_DIR) / "models" / "think2sing-small.t2s");
  edit(f);
  write_checkpoint_file(out, f);
}

Bytes model_bytes() { return test::read_file(fs::path(T2S_SOURCE_DIR) / "models" / "think2sing-small.t2s"); }

// ---------------------------------------------------------------- the scripted LLM server

std::string completion(const std::string& content) {
  return nlohmann::json({{"choices", {{{"index", 0}, {"message", {{"role", "assistant"}, {"content", content}}}}}}}).dump();
}

const char* kGoodSubs = R"({"subtitles": [{"line": 1, "region": "mouth", "start": 0.3, "end": 1.4, "description": "smile slightly"}]})";

// Step of a request (the first line of the user prompt names it).
std::string step_of(const std::string& body) {
  auto j = nlohmann::json::parse(body, nullptr, false);
  if (j.is_discarded()) return "?";
  const std::string user = j["messages"].back()["content"].get<std::string>();
  for (const char* s : {"Lyrics2Emo", "Emo2Subs", "Phrasing", "Validation"})
    if (user.substr(0, user.find('\n')).find(s) != std::string::npos) return s;
  return "?";
}

// One server for every LLM and transcription case; the first path segment of the URL chooses the behaviour.
class HostileServer {
 public:
  static HostileServer& get() {
    static HostileServer server;
    return server;
  }
  std::string url(const std::string& mode) const { return "http://127.0.0.1:" + std::to_string(port_) + "/" + mode + "/v1"; }
  ~HostileServer() {
    stopping_ = true;
    server_.stop();
    thread_.join();
  }

 private:
  HostileServer() {
    server_.Post(R"(/([a-z0-9-]+)/v1/chat/completions)", [this](const httplib::Request& req, httplib::Response& res) {
      const std::string mode = req.matches[1];
      const std::string step = step_of(req.body);
      auto answer = [&](const std::string& content) { res.set_content(completion(content), "application/json"); };
      if (mode == "empty") return answer("");
      if (mode == "empty-body") return res.set_content("", "application/json");
      if (mode == "html") return res.set_content("<html><body>502 Bad Gateway</body></html>", "text/html");
      if (mode == "prose") return answer("Sure! Here are some lovely subtitles for your song.");
      if (mode == "ten-mb") return answer(std::string(10u << 20, 'x'));
      if (mode == "ten-mb-braces") return answer(std::string(10u << 20, '{'));
      if (mode == "ten-mb-body") return res.set_content(std::string(10u << 20, '['), "application/json");
      if (mode == "never") {
        for (int i = 0; i < 600 && !stopping_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        return answer(kGoodSubs);
      }
      if (mode == "trickle") {
        // Headers at once, then one byte of body every 200 ms, forever.
        res.set_chunked_content_provider("application/json", [this](std::size_t, httplib::DataSink& sink) {
          std::this_thread::sleep_for(std::chrono::milliseconds(200));
          if (stopping_) return false;
          return sink.write(" ", 1);
        });
        return;
      }
      if (mode == "not-objects") return answer(R"({"subtitles": [1, "two", null, [3], {"region": 5, "line": "x"}]})");
      if (mode == "wrong-types") {
        if (step == "Lyrics2Emo") return answer(R"({"song_emotion": 3, "lines": [7, {"line": 1e300, "emotion": []}]})");
        if (step == "Validation") return answer(R"({"score": "high", "pass": false, "problems": [1, {"region": [], "problem": 7, "line": -4}]})");
        return answer(R"({"subtitles": [{"line": 99999999999999999999, "region": "mouth", "start": -1e308, "end": 1e308, "description": "smile slightly"}]})");
      }
      if (mode == "multibyte-cut") return answer(std::string(119, 'a') + "\xc3\xa9\xc3\xa9 not json");
      if (mode == "binary-404") {
        res.status = 404;
        return res.set_content(std::string("\xff\xfe\x00\x01 no such model \xc3", 20), "application/octet-stream");
      }
      return answer(kGoodSubs);
    });
    // The transcription endpoint (analyze --asr-url): the same hostile behaviours, and answers that are not a transcription.
    server_.Post(R"(/([a-z0-9-]+)/v1/audio/transcriptions)", [this](const httplib::Request& req, httplib::Response& res) {
      const std::string mode = req.matches[1];
      if (mode == "never") {
        for (int i = 0; i < 600 && !stopping_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      } else if (mode == "trickle") {
        res.set_chunked_content_provider("application/json", [this](std::size_t, httplib::DataSink& sink) {
          std::this_thread::sleep_for(std::chrono::milliseconds(200));
          if (stopping_) return false;
          return sink.write(" ", 1);
        });
        return;
      } else if (mode == "twenty-mb") {
        return res.set_content("{\"segments\": [" + std::string(20u << 20, ' ') + "]}", "application/json");
      } else if (mode == "html") {
        return res.set_content("<html><body>502 Bad Gateway</body></html>", "text/html");
      } else if (mode == "no-segments") {
        return res.set_content(R"({"text": "hello"})", "application/json");
      } else if (mode == "wrong-types") {
        return res.set_content(R"({"segments": [{"start": "0", "end": [], "text": 7}]})", "application/json");
      } else if (mode == "binary-500") {
        res.status = 500;
        return res.set_content(std::string("\xff\xfe\x00\x01 out of memory \xc3", 20), "application/octet-stream");
      }
      res.set_content(R"({"segments": [{"start": 0.2, "end": 1.4, "text": "la la la"}]})", "application/json");
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  httplib::Server server_;
  std::thread thread_;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
};

// ---------------------------------------------------------------- the manifest

struct Case {
  std::string id;
  std::function<void(const fs::path& dir)> make;  // writes the inputs into the case directory
  std::string args;                               // {d}: the case directory, {o}: its output directory
  int exit_code = 2;
  std::string error;                  // exit 2: a substring of the one error: line
  std::vector<std::string> outputs;   // exit 0: files under {o} that must exist and read back whole
  std::string server_mode;            // non-empty: {url} is the scripted server's URL for this mode
  double limit_s = 120.0;
  std::string warning;                // non-empty: a substring of a `warning:` line on stderr
};

const std::string kAnalyze = "analyze {d}/in -o {o}";
const std::string kLyrics = "analyze {d}/ok.wav --lyrics {d}/in -o {o}";
const std::string kAnnotate = "annotate {d}/in.npz -o {o}/subs.srt";
const std::string kExport = "export {d}/in.npz --format glb -o {o}/head.glb";
const std::string kAnimateModel = "animate {d}/ok.wav --lyrics {d}/ok.lrc --model {d}/in.t2s --no-video -o {o}";
const std::string kAnimateSubs = "animate {d}/ok.wav --subtitles {d}/in.srt --no-video -o {o}";
const std::string kSubtitlesLlm = "subtitles {d}/ok.wav --lyrics {d}/ok.lrc --retrieval none --llm-url {url} --llm-model m "
                                  "--llm-timeout 4 --rounds 2 -o {o}/subs.srt --trace {o}/trace.json";
const std::vector<std::string> kAnalysisFiles = {"analysis.json", "lines.srt", "features.t2sf"};
const std::vector<std::string> kAnimateFiles = {"analysis.json", "subtitles.srt", "motion.npz", "head.glb", "livelink.csv", "run.json"};

// Writes the file "in" (or "in.EXT") for a case from bytes.
std::function<void(const fs::path&)> file(const std::string& name, std::function<Bytes(const fs::path&)> bytes) {
  return [name, bytes](const fs::path& d) {
    base_song(d);
    write(d / name, bytes(d));
  };
}
std::function<void(const fs::path&)> text(const std::string& name, std::string content) {
  return file(name, [content](const fs::path&) { return content; });
}

std::string repeat(std::size_t n, const std::function<std::string(std::size_t)>& line) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += line(i);
  return s;
}

std::vector<Case> cases() {
  const Bytes nan_bytes = [] {
    std::vector<float> x(48000, std::numeric_limits<float>::quiet_NaN());
    return float_wav(x);
  }();
  std::vector<Case> c;
  auto audio = [&](std::string id, std::function<void(const fs::path&)> make, int code, std::string error) {
    c.push_back(Case{id, std::move(make), kAnalyze, code, std::move(error), code == 0 ? kAnalysisFiles : std::vector<std::string>{}, "", 120.0, ""});
  };
  // ---- audio, every format: empty, truncated, header-lying, extreme lengths, non-finite samples
  for (std::string ext : {"wav", "flac", "ogg", "mp3"}) {
    audio("audio-empty-" + ext, [ext](const fs::path& d) { base_song(d); write(d / "in", ""); fs::rename(d / "in", d / ("in." + ext)); }, 2, "file is empty");
    c.back().args = "analyze {d}/in." + ext + " -o {o}";
  }
  audio("audio-wav-header-only", text("in", wav_header(16000, 1, 16, 1, 32000).substr(0, 30)), 2, "not a readable audio file");
  audio("audio-wav-no-data", text("in", wav_header(16000, 1, 16, 1, 0)), 0, "");
  audio("audio-wav-claims-3-hours-holds-1-second",
        file("in", [](const fs::path&) { auto b = pcm16_wav(tone(1.0)); std::uint32_t n = 16000u * 2 * 10800; std::memcpy(&b[40], &n, 4); return b; }), 0, "");
  c.back().warning = "in: the header promises 10800.000 s of audio but the file holds 1.000 s";
  audio("audio-wav-rate-0", text("in", wav_header(0, 1, 16, 1, 200) + Bytes(200, '\0')), 2, "not a readable audio file");
  audio("audio-wav-rate-1hz", text("in", wav_header(1, 1, 16, 1, 200) + Bytes(200, '\0')), 2, "outside the supported");
  audio("audio-wav-rate-4ghz", text("in", wav_header(-1, 1, 16, 1, 200) + Bytes(200, '\0')), 2, "not a readable audio file");
  audio("audio-wav-0-channels", text("in", wav_header(16000, 0, 16, 1, 200) + Bytes(200, '\0')), 2, "not a readable audio file");
  audio("audio-wav-1000-channels", text("in", wav_header(16000, 1000, 16, 1, 8000) + Bytes(8000, '\x01')), 0, "");
  audio("audio-wav-bits-7", text("in", wav_header(16000, 1, 7, 1, 200) + Bytes(200, '\0')), 0, "");  // read as 8-bit
  audio("audio-wav-format-tag-garbage", text("in", wav_header(16000, 1, 16, 0x7777, 200) + Bytes(200, '\0')), 2, "Malformed 'fmt ' chunk");
  audio("audio-wav-1-sample", text("in", pcm16_wav({0.5f})), 0, "");
  audio("audio-wav-nan-samples", text("in", nan_bytes), 2, "sample 0 of channel 1 (at 0.000 s) is NaN");
  audio("audio-wav-inf-samples", file("in", [](const fs::path&) {
          std::vector<float> x(48000);
          for (std::size_t i = 0; i < x.size(); ++i) x[i] = i % 2 ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
          return float_wav(x);
        }), 2, "(at 0.000 s) is infinite");
  audio("audio-text-named-wav", text("in", "this is not audio\n"), 2, "not a readable audio file");
  audio("audio-flac-truncated", file("in", [](const fs::path&) { return head_bytes(fs::path(T2S_SOURCE_DIR) / "data/demo/daisy.flac", 6000); }), 2, "read error");
  audio("audio-flac-header-only", file("in", [](const fs::path&) { return head_bytes(fs::path(T2S_SOURCE_DIR) / "data/demo/daisy.flac", 42); }), 0, "");  // no frames: an empty song
  audio("audio-flac-corrupt-frames", file("in", [](const fs::path&) {
          Bytes b = test::read_file(fs::path(T2S_SOURCE_DIR) / "data/demo/daisy.flac");
          for (std::size_t i = 20000; i < std::min<std::size_t>(b.size(), 60000); ++i) b[i] = static_cast<char>(i * 7);
          return b;
        }), 2, "read error");
  for (std::string ext : {"ogg", "mp3"}) {
    audio("audio-" + ext + "-truncated", [ext](const fs::path& d) {
      base_song(d);
      ffmpeg_convert(d, ext);
      write(d / ("in." + ext), head_bytes(d / ("ok." + ext), 3000));
    }, ext == "ogg" ? 2 : 0, ext == "ogg" ? "file is malformed" : "");  // mp3: the frames that are there
    c.back().args = "analyze {d}/in." + ext + " -o {o}";
    audio("audio-" + ext + "-header-only", [ext](const fs::path& d) {
      base_song(d);
      ffmpeg_convert(d, ext);
      write(d / ("in." + ext), head_bytes(d / ("ok." + ext), ext == "ogg" ? 58 : 10));
    }, 2, ext == "ogg" ? "file is malformed" : "no audio frames found");
    c.back().args = "analyze {d}/in." + ext + " -o {o}";
  }
  // A real 3-hour file: 16 kHz mono 16-bit digital silence, 345.6 MB written sparsely (no disk use).
  audio("audio-3-hours-of-silence", [](const fs::path& d) {
    base_song(d);
    const std::uint32_t n = 16000u * 2 * 10800;
    write(d / "in", wav_header(16000, 1, 16, 1, n));
    fs::resize_file(d / "in", 44 + static_cast<std::uintmax_t>(n));
  }, 0, "");
  c.back().limit_s = 300.0;
  audio("audio-is-a-directory", [](const fs::path& d) { base_song(d); fs::create_directories(d / "in"); }, 2, "is actually a directory");

  // ---- lyrics: LRC and SRT
  auto lyrics = [&](std::string id, std::string name, std::function<void(const fs::path&)> make, int code, std::string error) {
    c.push_back(Case{id, std::move(make), "analyze {d}/ok.wav --lyrics {d}/" + name + " -o {o}", code, std::move(error),
                 code == 0 ? kAnalysisFiles : std::vector<std::string>{}, "", 120.0, ""});
  };
  lyrics("lrc-invalid-utf8", "in.lrc", text("in.lrc", "[00:01.00]hello \xff\xfe world\n"), 2, "invalid UTF-8");
  lyrics("lrc-binary-garbage", "in.lrc", file("in.lrc", [](const fs::path&) { Bytes b; for (int i = 0; i < 2560; ++i) b += char(i * 37); return b; }), 2, "UTF-8");
  lyrics("lrc-nul-bytes", "in.lrc", text("in.lrc", Bytes("[00:01.00]a\0b\n", 14)), 2, "NUL");
  lyrics("lrc-1mb-single-line", "in.lrc", text("in.lrc", "[00:01.00]" + std::string(1 << 20, 'a') + "\n"), 0, "");
  lyrics("lrc-1mb-line-without-tag", "in.lrc", text("in.lrc", std::string(1 << 20, 'a') + "\n"), 2, "no time tag");
  lyrics("lrc-200k-lines", "in.lrc", text("in.lrc", repeat(200000, [](std::size_t i) {
           char b[32];
           std::snprintf(b, sizeof b, "[%02zu:%02zu.%02zu]la\n", i / 6000 % 100, i / 100 % 60, i % 100);
           return std::string(b);
         })), 0, "");
  lyrics("lrc-seconds-out-of-range", "in.lrc", text("in.lrc", "[00:99.00]x\n"), 2, "malformed time tag");
  lyrics("lrc-negative-time", "in.lrc", text("in.lrc", "[-01:00.00]x\n[00:01.00]y\n"), 2, "malformed time tag");
  lyrics("lrc-huge-minutes", "in.lrc", text("in.lrc", "[99999999999999:00.00]x\n"), 2, "malformed time tag");
  lyrics("lrc-offset-overflow", "in.lrc", text("in.lrc", "[offset:+99999999999999999999999]\n[00:01.00]y\n[00:02.00]z\n"), 2, "out of range");
  lyrics("lrc-offset-negative-huge", "in.lrc", text("in.lrc", "[offset:-9223372036854775807]\n[00:01.00]y\n"), 2, "out of range");
  lyrics("lrc-times-after-the-song", "in.lrc", text("in.lrc", "[59:00.00]x\n[59:30.00]y\n"), 0, "");
  lyrics("lrc-reversed-word-times", "in.lrc", text("in.lrc", "[00:01.00]<00:02.50>a <00:01.20>b <00:02.00>c\n[00:02.80]\n"), 2,
         "in.lrc:1: word time tag '<00:01.20>' is earlier than the one before it");
  lyrics("lrc-reversed-lines", "in.lrc", text("in.lrc", "[00:02.50]last\n[00:01.00]first\n[00:00.20]zero\n"), 0, "");
  lyrics("lrc-empty", "in.lrc", text("in.lrc", ""), 0, "");
  lyrics("srt-reversed-interval", "in.srt", text("in.srt", "1\n00:00:02,000 --> 00:00:01,000\nhello\n\n"), 2, "end time is before start time");
  lyrics("srt-negative-time", "in.srt", text("in.srt", "1\n-00:00:01,000 --> 00:00:01,000\nhello\n\n"), 2, "bad start time");
  lyrics("srt-minutes-out-of-range", "in.srt", text("in.srt", "1\n00:61:00,000 --> 00:62:00,000\nhello\n\n"), 2, "bad start time '00:61:00,000'");
  lyrics("srt-huge-hours", "in.srt", text("in.srt", "1\n99999999999:00:00,000 --> 99999999999:00:01,000\nhello\n\n"), 2, "bad start time");
  lyrics("srt-garbage", "in.srt", text("in.srt", "\x01\x02 garbage --> ???\n\n"), 2, "in.srt:1: bad start time");
  lyrics("srt-invalid-utf8", "in.srt", text("in.srt", "1\n00:00:01,000 --> 00:00:02,000\n\xc3\x28\n\n"), 2, "invalid UTF-8");
  lyrics("srt-1mb-single-line", "in.srt", text("in.srt", "1\n00:00:01,000 --> 00:00:02,000\n" + std::string(1 << 20, 'b') + "\n\n"), 0, "");
  lyrics("srt-200k-blocks", "in.srt", text("in.srt", repeat(200000, [](std::size_t i) {
           char b[96];
           const std::size_t ms = i * 5;
           std::snprintf(b, sizeof b, "%zu\n00:%02zu:%02zu,%03zu --> 00:%02zu:%02zu,%03zu\nla\n\n", i + 1, ms / 60000 % 60, ms / 1000 % 60, ms % 1000,
                         (ms + 4) / 60000 % 60, (ms + 4) / 1000 % 60, (ms + 4) % 1000);
           return std::string(b);
         })), 0, "");
  lyrics("srt-empty", "in.srt", text("in.srt", ""), 0, "");
  lyrics("srt-zero-length-interval", "in.srt", text("in.srt", "1\n00:00:01,000 --> 00:00:01,000\nhello\n\n"), 0, "");
  lyrics("lyrics-over-64-mib", "in.txt", [](const fs::path& d) {
    base_song(d);
    write(d / "in.txt", "la\n");
    fs::resize_file(d / "in.txt", (64u << 20) + 1);
  }, 2, "larger than the limit of 67108864");

  // ---- motion subtitles (animate --subtitles)
  auto subs = [&](std::string id, std::string content, int code, std::string error) {
    c.push_back(Case{id, text("in.srt", std::move(content)), kAnimateSubs, code, std::move(error),
                 code == 0 ? kAnimateFiles : std::vector<std::string>{}, "", 120.0, ""});
  };
  subs("subtitles-unknown-region", "1\n00:00:00,500 --> 00:00:01,500\nnose: wiggles\n\n", 2, "region");
  subs("subtitles-reversed-interval", "1\n00:00:02,000 --> 00:00:01,000\nmouth: smile slightly\n\n", 2, "end time is before start time");
  subs("subtitles-negative-time", "1\n-00:00:01,000 --> 00:00:01,000\nmouth: smile slightly\n\n", 2, "bad start time '-00:00:01,000'");
  subs("subtitles-invalid-utf8", "1\n00:00:00,500 --> 00:00:01,500\nmouth: \xe2\x28\xa1\n\n", 2, "invalid UTF-8");
  subs("subtitles-1mb-description", "1\n00:00:00,500 --> 00:00:01,500\nmouth: " + std::string(1 << 20, 'o') + "\n\n", 0, "");
  subs("subtitles-after-the-song", "1\n10:00:00,000 --> 10:00:05,000\nmouth: smile slightly\n\n", 0, "");
  subs("subtitles-50k-events", repeat(50000, [](std::size_t i) {
         char b[128];
         const std::size_t ms = i * 2;
         std::snprintf(b, sizeof b, "%zu\n00:00:%02zu,%03zu --> 00:00:%02zu,%03zu\n%s: smile slightly\n\n", i + 1, ms / 1000 % 60, ms % 1000,
                       (ms + 1) / 1000 % 60, (ms + 1) % 1000, i % 2 ? "mouth" : "eyes");
         return std::string(b);
       }), 0, "");
  subs("subtitles-garbage", "<<<>>> --> ;;;\n", 2, "in.srt:1: bad start time");

  // ---- lyrics the G2P cannot read: a warning that names the words, and the analysis all the same
  // (private-use characters: espeak-ng reads nothing of them; it reads emoji by name)
  c.push_back(Case{"lyrics-without-phonemes", text("in.txt", "\xEE\x80\x80\xEE\x80\x81 la\n"),
                   "analyze {d}/ok.wav --lyrics {d}/in.txt -o {o}", 0, "", kAnalysisFiles, "", 120.0, "no phonemes for"});

  // ---- phone labels (think2sing lips)
  auto labels = [&](std::string id, Bytes bytes, int code, std::string error, bool names = true) {
    c.push_back(Case{id, [bytes, names](const fs::path& d) {
                       write(d / "ok.npz", npz_bytes(names ? motion_arrays() : without(motion_arrays(), "expression_names")));
                       write(d / "in.phones", bytes);
                     },
                     "lips {d}/ok.npz --phones {d}/in.phones --json {o}/lips.json", code, std::move(error),
                     code == 0 ? std::vector<std::string>{"lips.json"} : std::vector<std::string>{}, "", 120.0, ""});
  };
  labels("phones-two-fields", "0.1 0.2\n", 2, "in.phones': line 1: expected 'start end phone'");
  labels("phones-not-numbers", "0.1 0.2 a\n0.2 x b\n", 2, "line 2: times '0.2' 'x' are not numbers");
  labels("phones-end-before-start", "0.5 0.2 a\n", 2, "line 1: times must be finite with the end at or after the start");
  labels("phones-nan", "nan 0.2 a\n", 2, "line 1: times must be finite");
  labels("phones-binary", Bytes("\x00\xff\xfe\x01", 4), 2, "in.phones");
  labels("phones-empty", "", 0, "");
  labels("phones-motion-without-arkit-names", "0.1 0.2 a\n", 2, "lip metrics need the ARKit channels", false);

  // ---- motion .npz (annotate and export)
  auto motion = [&](std::string id, std::function<Bytes()> bytes, int code, std::string error, const std::string& args = kAnnotate) {
    c.push_back(Case{id, [bytes](const fs::path& d) { base_song(d); write(d / "in.npz", bytes()); }, args, code, std::move(error),
                 code == 0 ? std::vector<std::string>{args == kAnnotate ? "subs.srt" : "head.glb"} : std::vector<std::string>{}, "", 120.0, ""});
  };
  motion("npz-empty", [] { return Bytes(); }, 2, "file is empty");
  motion("npz-not-a-zip", [] { return Bytes("expression = [1, 2, 3]\n"); }, 2, "not a valid .npz/zip archive");
  motion("npz-truncated", [] { Bytes b = npz_bytes(motion_arrays()); return b.substr(0, b.size() / 2); }, 2, "not a valid .npz/zip archive");
  motion("npz-truncated-compressed", [] { Bytes b = npz_bytes(motion_arrays(), true); return b.substr(0, b.size() - 30); }, 2, "no end-of-central-directory record");
  motion("npz-missing-expression", [] { return npz_bytes(without(motion_arrays(), "expression")); }, 2, "missing key 'expression'");
  motion("npz-missing-fps", [] { return npz_bytes(without(motion_arrays(), "fps")); }, 2, "missing key 'fps'");
  motion("npz-no-arrays", [] { return ZipWriter().finish(); }, 2, "archive holds no arrays");
  motion("npz-jaw-wrong-shape", [] { auto a = motion_arrays(); a["jaw_pose"] = npy_float32({30, 2}, std::vector<float>(60)); return npz_bytes(a); }, 2, "jaw_pose must have shape");
  motion("npz-expression-1d", [] { auto a = motion_arrays(); a["expression"] = npy_float32({30}, std::vector<float>(30)); return npz_bytes(a); }, 2, "expression must have shape");
  motion("npz-expression-strings", [] { auto a = motion_arrays(); a["expression"] = npy_unicode(std::vector<std::string>(60, "x"), false); a["expression"].shape = {30, 2}; return npz_bytes(a); }, 2, "expected a numeric array");
  motion("npz-frames-mismatch", [] { auto a = motion_arrays(); a["neck_pose"] = npy_float32({29, 3}, std::vector<float>(87)); return npz_bytes(a); }, 2, "frames");
  motion("npz-nan-expression", [] {
    auto a = motion_arrays();
    auto v = a["expression"].to_float("x");
    v[v.size() / 2] = std::numeric_limits<float>::quiet_NaN();
    a["expression"] = npy_float32(a["expression"].shape, v);
    return npz_bytes(a);
  }, 2, "non-finite");
  motion("npz-inf-jaw", [] {
    auto a = motion_arrays();
    auto v = a["jaw_pose"].to_float("x");
    v[3] = std::numeric_limits<float>::infinity();
    a["jaw_pose"] = npy_float32({30, 3}, v);
    return npz_bytes(a);
  }, 2, "non-finite");
  motion("npz-fps-zero", [] { auto a = motion_arrays(); a["fps"] = npy_float32_scalar(0.0f); return npz_bytes(a); }, 2, "fps");
  motion("npz-fps-nan", [] { auto a = motion_arrays(); a["fps"] = npy_float32_scalar(std::nanf("")); return npz_bytes(a); }, 2, "fps");
  motion("npz-fps-array", [] { auto a = motion_arrays(); a["fps"] = npy_float32({3}, {30, 30, 30}); return npz_bytes(a); }, 2, "fps must be a scalar");
  motion("npz-object-dtype", [] { return motion_with_raw("expression", raw_npy("{'descr': '|O8', 'fortran_order': False, 'shape': (30, 2), }", Bytes(480, '\0'))); }, 2, "pickled");
  motion("npz-float16", [] { return motion_with_raw("jaw_pose", raw_npy("{'descr': '<f2', 'fortran_order': False, 'shape': (30, 3), }", Bytes(180, '\0'))); }, 2, "float16");
  motion("npz-shape-larger-than-data", [] { return motion_with_raw("jaw_pose", raw_npy("{'descr': '<f4', 'fortran_order': False, 'shape': (3000000, 3), }", Bytes(360, '\0'))); }, 2, "truncated");
  motion("npz-shape-overflows", [] { return motion_with_raw("jaw_pose", raw_npy("{'descr': '<f4', 'fortran_order': False, 'shape': (1099511627776, 1099511627776, 3), }", Bytes(360, '\0'))); }, 2, "array is implausibly large");
  motion("npz-zero-frames-huge-width", [] { auto a = motion_arrays(0); a["expression"] = npy_float32({0, std::size_t{1} << 38}, {}); a.erase("expression_names"); return npz_bytes(a); }, 2, "274877906944 expression coefficients");
  motion("npz-header-garbage", [] { return motion_with_raw("jaw_pose", raw_npy("{'descr': '<f4', 'shape': ((((((, }", Bytes(360, '\0'))); }, 2, "malformed .npy header");
  motion("npz-crc-mismatch", [] { Bytes b = npz_bytes(motion_arrays()); b[b.find("\x93NUMPY") + 200] ^= 0x5a; return b; }, 2, "CRC-32 mismatch");
  motion("npz-zip-bomb-declared-100-gib", [] { return lie_about_sizes(npz_bytes(motion_arrays(), true), 0xffffffffu); }, 2, "exceeds the limit");
  motion("npz-zip-bomb-lying-size", [] { return lie_about_sizes(deflated_bomb(64u << 20), 1000); }, 2, "inflates to more than its declared size");
  motion("npz-zip-bomb-3-gib", [] { return deflated_bomb(3ull << 30); }, 2, "exceeds the limit");
  motion("npz-10000-members", [] {
    ZipWriter z;
    for (int i = 0; i < 10000; ++i) z.add("a" + std::to_string(i) + ".npy", serialize_npy(npy_float32_scalar(1.0f)));
    return z.finish();
  }, 2, "missing key");
  motion("npz-zero-frames", [] { return npz_bytes(motion_arrays(0)); }, 0, "");
  motion("npz-big-endian-fortran", [] {
    auto a = motion_arrays(4);
    std::vector<float> v = a["jaw_pose"].to_float("x");
    Bytes payload;
    for (std::size_t col = 0; col < 3; ++col)
      for (std::size_t row = 0; row < 4; ++row) {
        float f = v[row * 3 + col];
        char b[4];
        std::memcpy(b, &f, 4);
        payload += {b[3], b[2], b[1], b[0]};
      }
    ZipWriter z;
    for (const auto& [k, arr] : a) z.add(k + ".npy", k == "jaw_pose" ? raw_npy("{'descr': '>f4', 'fortran_order': True, 'shape': (4, 3), }", payload) : serialize_npy(arr));
    return z.finish();
  }, 0, "");
  motion("export-npz-nan", [] { auto a = motion_arrays(); auto v = a["expression"].to_float("x"); v[0] = std::nanf(""); a["expression"] = npy_float32(a["expression"].shape, v); return npz_bytes(a); }, 2, "non-finite", kExport);
  // Fewer coefficients than the head has: a valid glb with morph targets for those E (the rest stay neutral).
  motion("export-npz-wrong-width-for-head", [] { auto a = motion_arrays(); a["expression"] = npy_float32({30, 7}, std::vector<float>(210)); a.erase("expression_names"); return npz_bytes(a); }, 0, "", kExport);
  motion("export-npz-zero-frames", [] { return npz_bytes(motion_arrays(0)); }, 0, "", kExport);

  // ---- avatars (export --avatar): not glTF, lying chunk lengths, references out of range, morph
  // targets of the wrong length, data outside the file, nothing ARKit-named; nothing written
  const std::string avatar_args = "export {d}/in.npz --format glb --avatar {d}/avatar.glb -o {o}/driven.glb";
  auto avatar = [&](std::string id, std::function<Bytes()> bytes, std::string error) {
    c.push_back(Case{id, [bytes](const fs::path& d) { base_song(d); write(d / "in.npz", npz_bytes(motion_arrays())); write(d / "avatar.glb", bytes()); },
                     avatar_args, 2, std::move(error), {}, "", 120.0, ""});
  };
  static const Bytes kAvatar = test::make_avatar(test::AvatarKind::kGlb, {"jawOpen", "mouthSmileLeft", "eyeBlinkLeft"});
  // The avatar with its JSON edited (the binary chunk kept).
  auto edited_avatar = [](std::function<void(nlohmann::json&)> edit) {
    test::Glb g = test::parse_glb(kAvatar);
    edit(g.json);
    return glb_container(g.json.dump(), g.bin);
  };
  auto patched = [](std::size_t at, std::uint32_t value) {
    Bytes b = kAvatar;
    std::memcpy(&b[at], &value, 4);
    return b;
  };
  avatar("avatar-empty", [] { return Bytes(); }, "no 'glTF' magic");
  avatar("avatar-text", [] { return Bytes("my avatar, honest\n"); }, "no 'glTF' magic");
  avatar("avatar-gltf-json-not-binary", [] { return Bytes(R"({"asset": {"version": "2.0"}, "meshes": []})"); }, "no 'glTF' magic");
  avatar("avatar-truncated", [] { return kAvatar.substr(0, kAvatar.size() / 2); }, "header claims");
  avatar("avatar-claims-2gb", [patched] { return patched(8, 2147483648u); }, "header claims 2147483648 bytes");
  avatar("avatar-json-chunk-overlong", [patched] { return patched(12, 0x7ffffff0u); }, "JSON chunk claims");
  avatar("avatar-bin-chunk-overlong", [] {
    Bytes b = kAvatar;
    std::uint32_t json_len;
    std::memcpy(&json_len, &b[12], 4);
    const std::uint32_t claim = 0x40000000u;
    std::memcpy(&b[20 + json_len], &claim, 4);
    return b;
  }, "BIN chunk claims");
  avatar("avatar-json-not-an-object", [edited_avatar] { return edited_avatar([](nlohmann::json& j) { j = nlohmann::json::array({1, 2, 3}); }); }, "not an object");
  avatar("avatar-accessor-past-its-buffer", [edited_avatar] {
    return edited_avatar([](nlohmann::json& j) { j["bufferViews"][0]["byteLength"] = 1u << 30; });
  }, "past its buffer");
  avatar("avatar-mesh-names-missing-accessor", [edited_avatar] {
    return edited_avatar([](nlohmann::json& j) { j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9999; });
  }, "accessors 9999 does not exist");
  avatar("avatar-morph-target-wrong-length", [edited_avatar] {
    return edited_avatar([](nlohmann::json& j) {
      const int acc = j["meshes"][0]["primitives"][0]["targets"][0]["POSITION"];
      j["accessors"][acc]["count"] = j["accessors"][acc]["count"].get<int>() - 7;
      j["accessors"][acc]["sparse"]["count"] = 1;
    });
  }, "morph target 0");
  avatar("avatar-external-buffer", [edited_avatar] { return edited_avatar([](nlohmann::json& j) { j["buffers"][0]["uri"] = "avatar.bin"; }); }, "buffer");
  avatar("avatar-no-arkit-names", [edited_avatar] {
    return edited_avatar([](nlohmann::json& j) { j["meshes"][0]["extras"]["targetNames"] = {"Key 1", "Key 2", "smile"}; });
  }, "no morph target named after an ARKit blendshape");
  avatar("avatar-vrm-bone-names-no-node", [edited_avatar] {
    return edited_avatar([](nlohmann::json& j) {
      j["extensions"] = {{"VRMC_vrm", {{"specVersion", "1.0"}, {"humanoid", {{"humanBones", {{"head", {{"node", 999}}}}}}}}}};
    });
  }, "nodes 999 does not exist");

  // ---- checkpoints (animate --model; train --resume is below)
  auto ckpt = [&](std::string id, std::function<void(const fs::path&)> make, std::string error) {
    c.push_back(Case{id, [make](const fs::path& d) { base_song(d); make(d / "in.t2s"); }, kAnimateModel, 2, std::move(error), {}, "", 120.0, ""});
  };
  ckpt("checkpoint-empty", [](const fs::path& p) { write(p, ""); }, "not a think2sing checkpoint");
  ckpt("checkpoint-text", [](const fs::path& p) { write(p, "not a checkpoint at all, just text"); }, "not a think2sing checkpoint");
  ckpt("checkpoint-truncated-half", [](const fs::path& p) { Bytes b = model_bytes(); write(p, b.substr(0, b.size() / 2)); }, "truncated");
  ckpt("checkpoint-truncated-in-header", [](const fs::path& p) { write(p, model_bytes().substr(0, 30)); }, "not a think2sing checkpoint");
  ckpt("checkpoint-trailing-bytes", [](const fs::path& p) { write(p, model_bytes() + "extra"); }, "trailing bytes");
  ckpt("checkpoint-wrong-version", [](const fs::path& p) { Bytes b = model_bytes(); b[8] = 7; write(p, b); }, "format version 7");
  ckpt("checkpoint-sizes-overflow", [](const fs::path& p) { Bytes b = model_bytes(); std::memset(&b[16], 0xff, 16); write(p, b); }, "truncated");
  ckpt("checkpoint-checksum-mismatch", [](const fs::path& p) { Bytes b = model_bytes(); b[b.size() / 2] ^= 0x10; write(p, b); }, "checksum");
  ckpt("checkpoint-header-not-json", [](const fs::path& p) {
    CheckpointFile f = read_checkpoint_file(fs::path(T2S_SOURCE_DIR) / "models" / "think2sing-small.t2s");
    // Write by hand: a header that is not JSON, with a correct CRC.
    const std::string header = "{this is not json";
    Bytes b("T2SCKPT\0", 8);
    put_u32(b, kCheckpointVersion), put_u32(b, 0);
    std::uint64_t hn = header.size(), an = f.archive.size();
    b.append(reinterpret_cast<const char*>(&hn), 8).append(reinterpret_cast<const char*>(&an), 8);
    uLong crc = crc32(0L, Z_NULL, 0);
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(header.data()), header.size());
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(f.archive.data()), f.archive.size());
    put_u32(b, static_cast<std::uint32_t>(crc));
    write(p, b + header + f.archive);
  }, "checkpoint header");
  ckpt("checkpoint-header-missing-config", [](const fs::path& p) { edited_checkpoint(p, [](CheckpointFile& f) { f.header.erase("config"); }); }, "checkpoint header");
  ckpt("checkpoint-header-wrong-types", [](const fs::path& p) { edited_checkpoint(p, [](CheckpointFile& f) { f.header["vocabulary"] = 42; f.header["step"] = "many"; }); }, "checkpoint header");
  ckpt("checkpoint-step-1e30", [](const fs::path& p) { edited_checkpoint(p, [](CheckpointFile& f) { f.header["step"] = 1e30; }); }, "/step must be an integer");
  ckpt("checkpoint-window-beyond-int", [](const fs::path& p) { edited_checkpoint(p, [](CheckpointFile& f) { f.header["train"]["window"] = 4294967296LL; }); }, "/train/window must be an integer");
  ckpt("checkpoint-not-a-generator", [](const fs::path& p) { edited_checkpoint(p, [](CheckpointFile& f) { f.header["kind"] = "something-else"; }); }, "not a generator checkpoint");
  ckpt("checkpoint-absurd-config", [](const fs::path& p) { edited_checkpoint(p, [](CheckpointFile& f) { f.header["config"]["num_expressions"] = 2000000000; }); }, "do not match");
  ckpt("checkpoint-negative-window", [](const fs::path& p) { edited_checkpoint(p, [](CheckpointFile& f) { f.header["train"]["window"] = -1; }); }, "window");
  ckpt("checkpoint-negative-config", [](const fs::path& p) { edited_checkpoint(p, [](CheckpointFile& f) { f.header["config"]["d_model"] = -64; }); }, "in.t2s': model config: inconsistent sizes");
  ckpt("checkpoint-archive-garbage", [](const fs::path& p) { edited_checkpoint(p, [](CheckpointFile& f) { f.archive = std::string(4096, 'g'); }); }, "checkpoint weights do not match the model");
  ckpt("checkpoint-archive-empty", [](const fs::path& p) { edited_checkpoint(p, [](CheckpointFile& f) { f.archive.clear(); }); }, "checkpoint holds no weights");

  // ---- LLM replies (subtitles --llm-url against the scripted server): a documented valid result,
  // the offline reasoner's or the rounds' repair, never a crash or a hang
  auto llm = [&](std::string id, std::string mode) {
    c.push_back({id, base_song, kSubtitlesLlm, 0, "", {"subs.srt", "trace.json"}, mode, 120.0, ""});
  };
  llm("llm-empty-content", "empty");
  llm("llm-empty-body", "empty-body");
  llm("llm-html-body", "html");
  llm("llm-prose-not-json", "prose");
  llm("llm-10-mb-content", "ten-mb");
  llm("llm-10-mb-of-braces", "ten-mb-braces");
  llm("llm-10-mb-body-not-json", "ten-mb-body");
  llm("llm-never-answers", "never");
  llm("llm-answer-never-finishes", "trickle");
  llm("llm-subtitles-not-objects", "not-objects");
  llm("llm-wrong-json-types", "wrong-types");
  llm("llm-utf8-cut-in-quote", "multibyte-cut");
  llm("llm-binary-404", "binary-404");

  // ---- transcription replies (analyze --asr-url): exit 2 naming the server, never a hang
  auto asr = [&](std::string id, std::string mode, std::string error) {
    c.push_back({id, base_song, "analyze {d}/ok.wav --asr-url {url} --asr-timeout 4 -o {o}", 2, std::move(error), {}, mode, 60.0, ""});
  };
  asr("asr-never-answers", "never", "no whole answer within --asr-timeout 4 s");
  asr("asr-answer-never-finishes", "trickle", "no whole answer within --asr-timeout 4 s");
  asr("asr-20-mb-answer", "twenty-mb", "the answer is larger than 16 MiB");
  asr("asr-html-body", "html", "the transcription is not valid JSON");
  asr("asr-no-segments", "no-segments", "has no \"segments\"");
  asr("asr-wrong-json-types", "wrong-types", "lacks numeric start/end or text");
  asr("asr-binary-500", "binary-500", "answered HTTP 500");
  c.push_back({"asr-answers", base_song, "analyze {d}/ok.wav --asr-url {url} --asr-timeout 4 -o {o}", 0, "", kAnalysisFiles, "fine", 60.0, ""});
  return c;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.id; }

class Hostile : public ::testing::TestWithParam<Case> {};

std::string substitute(std::string s, const std::map<std::string, std::string>& values) {
  for (const auto& [k, v] : values)
    for (std::size_t at; (at = s.find(k)) != std::string::npos;) s.replace(at, k.size(), v);
  return s;
}

TEST_P(Hostile, FailsCleanlyOrGivesAValidResult) {
  const Case& c = GetParam();
  const fs::path d = test::scratch_dir("hostile-" + c.id);
  const fs::path out = d / "out";
  ASSERT_NO_THROW(c.make(d));
  const bool file_output = c.args.find("{o}/") != std::string::npos;
  if (file_output) fs::create_directories(out);
  std::map<std::string, std::string> values = {{"{d}", d.string()}, {"{o}", out.string()}};
  if (!c.server_mode.empty()) values["{url}"] = HostileServer::get().url(c.server_mode);
  const std::string args = substitute("--threads 1 " + c.args, values);
  const auto r = test::run_hostile(test::split_args(args), d / "log", c.limit_s,
                                   {{"THINK2SING_LLM_CACHE", (d / "llm-cache.sqlite").string()}});
  std::cout << "[hostile] " << c.id << ": exit " << r.exit_code << " signal " << r.signal << ", " << r.max_rss_kb / 1024
            << " MiB peak, " << r.seconds << " s\n";
  const std::string shown = "think2sing " + args + "\nstderr:\n" + r.err.substr(0, 4000);
  ASSERT_FALSE(r.timed_out) << "killed after " << c.limit_s << " s (a hang): " << shown;
  ASSERT_EQ(r.signal, 0) << "killed by signal " << r.signal << ": " << shown;
  EXPECT_LT(r.max_rss_kb, kMaxRssKb) << shown;
  ASSERT_EQ(r.exit_code, c.exit_code) << shown;
  const auto errors = test::error_lines(r.err);
  const auto files = test::files_under(out);
  if (!c.warning.empty()) {
    bool warned = false;
    std::istringstream lines(r.err);
    for (std::string line; std::getline(lines, line);) warned |= line.rfind("warning: ", 0) == 0 && line.find(c.warning) != std::string::npos;
    EXPECT_TRUE(warned) << "expected a warning with '" << c.warning << "': " << shown;
  }
  if (c.exit_code == 2) {
    ASSERT_EQ(errors.size(), 1u) << shown;
    ASSERT_FALSE(c.error.empty()) << "an exit-2 case names a substring of its error; this run said: " << errors[0];
    EXPECT_EQ(errors[0].rfind("error: internal", 0), std::string::npos) << shown;
    EXPECT_NE(errors[0].find(c.error), std::string::npos) << "expected '" << c.error << "' in: " << errors[0];
    EXPECT_TRUE(files.empty()) << "a failed run left " << files.front() << ": " << shown;
  } else {
    EXPECT_TRUE(errors.empty()) << shown;
    for (const auto& f : files) EXPECT_FALSE(test::is_temp_name(f)) << "temporary file left: " << f;
    for (const auto& name : c.outputs) {
      ASSERT_TRUE(fs::exists(out / name)) << name << " missing: " << shown;
      EXPECT_EQ(test::incomplete_output(out / name), "") << name;
    }
  }
  // Whatever the run wrote reads back whole.
  for (const auto& f : files) EXPECT_EQ(test::incomplete_output(out / f), "") << f;
  // The big inputs (3-hour file, 64 MiB lyrics) do not stay in the build folder.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(d, ec))
    if (e.is_regular_file(ec) && e.file_size(ec) > (64u << 20)) fs::remove(e.path(), ec);
}

INSTANTIATE_TEST_SUITE_P(Corpus, Hostile, ::testing::ValuesIn(cases()), [](const auto& info) {
  std::string name = info.param.id;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
});

TEST(HostileCorpus, HasAtLeastFortyCasesWithUniqueIds) {
  const auto all = cases();
  EXPECT_GE(all.size(), 40u);
  std::set<std::string> ids;
  for (const auto& c : all) EXPECT_TRUE(ids.insert(c.id).second) << c.id;
}

}  // namespace
}  // namespace t2s
