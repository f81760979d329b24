#pragma once
// What an upload is, from its bytes (never from its name or the browser's content type):
// audio by the magic numbers of the containers the audio decoder reads, lyrics as UTF-8 text.
#include <optional>
#include <string>
#include <string_view>

namespace t2s {

enum class AudioContainer { kWav, kFlac, kOgg, kMp3 };

// Bytes a sniffer needs from the start of a file.
inline constexpr std::size_t kSniffBytes = 12;

// WAV ("RIFF....WAVE"), FLAC ("fLaC"), Ogg ("OggS"), MP3 ("ID3" tag or an MPEG audio frame sync);
// nullopt for anything else (including fewer than kSniffBytes bytes).
std::optional<AudioContainer> sniff_audio(std::string_view head);

// "wav", "flac", "ogg", "mp3": the extension the upload is stored under.
std::string_view audio_extension(AudioContainer c);
// "audio/wav", "audio/flac", "audio/ogg", "audio/mpeg".
std::string_view audio_mime_type(AudioContainer c);

// Lyrics are text: valid UTF-8 without NUL bytes. Returns the problem, or nullopt when fine.
std::optional<std::string> lyrics_problem(std::string_view bytes);

// "lrc", "srt" or "txt": the lyrics loader picks the format from the extension, so the client's
// file name is used for that choice only (anything else is stored as "txt").
std::string_view lyrics_extension(std::string_view client_file_name);

}  // namespace t2s
