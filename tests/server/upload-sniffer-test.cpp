// Uploads are judged by their bytes: the real demo song and headers of each container, and
// things that only pretend (a name, a text file, a short file).
#include <gtest/gtest.h>

#include <filesystem>

#include "test-support.h"
#include "think2sing/server/upload-sniffer.h"

namespace t2s {
namespace {

TEST(UploadSniffer, KnowsTheContainersTheDecoderReads) {
  const std::string flac = test::read_file(std::filesystem::path(T2S_SOURCE_DIR) / "data" / "demo" / "daisy.flac");
  EXPECT_EQ(sniff_audio(flac), AudioContainer::kFlac);
  EXPECT_EQ(sniff_audio(std::string("RIFF\x24\x08\x00\x00WAVEfmt ", 16)), AudioContainer::kWav);
  EXPECT_EQ(sniff_audio(std::string("OggS\x00\x02\x00\x00\x00\x00\x00\x00", 12)), AudioContainer::kOgg);
  EXPECT_EQ(sniff_audio(std::string("ID3\x04\x00\x00\x00\x00\x00\x00\x00\x00", 12)), AudioContainer::kMp3);
  // MPEG-1 layer III, 128 kbit/s, 44.1 kHz frame header
  EXPECT_EQ(sniff_audio(std::string("\xFF\xFB\x90\x64\x00\x00\x00\x00\x00\x00\x00\x00", 12)), AudioContainer::kMp3);
  EXPECT_EQ(audio_extension(AudioContainer::kFlac), "flac");
  EXPECT_EQ(audio_mime_type(AudioContainer::kMp3), "audio/mpeg");
}

TEST(UploadSniffer, RefusesWhatOnlyLooksLikeAudio) {
  EXPECT_FALSE(sniff_audio("fLaC"));                                    // too short to judge
  EXPECT_FALSE(sniff_audio(std::string("RIFF\x24\x08\x00\x00" "AVI LIST", 16)));  // RIFF, but a video
  EXPECT_FALSE(sniff_audio("<html><body>song.mp3</body></html>"));
  EXPECT_FALSE(sniff_audio(std::string("\xFF\xFF\xFF\xFF\x00\x00\x00\x00\x00\x00\x00\x00", 12)));  // bad bitrate index
  EXPECT_FALSE(sniff_audio(std::string("\x7F" "ELF\x02\x01\x01\x00\x00\x00\x00\x00", 12)));
}

TEST(UploadSniffer, LyricsMustBeUtf8Text) {
  const std::string lyrics = test::read_file(std::filesystem::path(T2S_SOURCE_DIR) / "data" / "demo" / "daisy.txt");
  EXPECT_FALSE(lyrics_problem(lyrics).has_value());
  EXPECT_FALSE(lyrics_problem("Ça ira, Смуглянка, 月亮代表我的心").has_value());
  auto latin1 = lyrics_problem("Caf\xE9 au lait");
  ASSERT_TRUE(latin1.has_value());
  EXPECT_NE(latin1->find("offset 3"), std::string::npos) << *latin1;
  EXPECT_TRUE(lyrics_problem(std::string("text\0more", 9)).has_value());
  EXPECT_EQ(lyrics_extension("song.LRC"), "lrc");
  EXPECT_EQ(lyrics_extension("song.srt"), "srt");
  EXPECT_EQ(lyrics_extension("song.txt"), "txt");
  EXPECT_EQ(lyrics_extension("../../evil.sh"), "txt");
  EXPECT_EQ(lyrics_extension("noextension"), "txt");
}

}  // namespace
}  // namespace t2s
