// Random instrumental pieces for the voice detector's bands: valid MIDI, deterministic, no voice program.
#include "think2sing/synth/instrumental-piece.h"

#include <gtest/gtest.h>

#include <random>

namespace t2s {
namespace {

TEST(InstrumentalPiece, IsDeterministicMidiWithoutAVoiceProgram) {
  std::mt19937_64 a(5), b(5), c(6);
  const std::string x = random_instrumental_midi(20.0, a), y = random_instrumental_midi(20.0, b);
  EXPECT_EQ(x, y);
  EXPECT_NE(x, random_instrumental_midi(20.0, c));
  ASSERT_GT(x.size(), 100u);
  EXPECT_EQ(x.substr(0, 4), "MThd");
  // Over many pieces: every program change names an instrument, never GM's choir, voice or synth voice.
  std::mt19937_64 rng(1);
  for (int piece = 0; piece < 200; ++piece) {
    const std::string midi = random_instrumental_midi(10.0, rng);
    for (std::size_t i = 0; i + 1 < midi.size(); ++i) {
      const auto status = static_cast<unsigned char>(midi[i]);
      if ((status & 0xF0) == 0xC0 && i > 0 && static_cast<unsigned char>(midi[i - 1]) == 0) {  // delta 0, program
        const int program = static_cast<unsigned char>(midi[i + 1]);
        EXPECT_FALSE(program >= 52 && program <= 54) << "piece " << piece << " uses program " << program;
      }
    }
  }
}

}  // namespace
}  // namespace t2s
