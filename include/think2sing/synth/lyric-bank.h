#pragma once
// The synthetic corpus' lyric bank: lines written for this project plus lines of public-domain
// songs ("Daisy Bell", "Loch Lomond", "Oh My Darling, Clementine", "Home on the Range",
// "Auld Lang Syne", "Amazing Grace", "Shenandoah", "My Bonnie Lies over the Ocean",
// "Red River Valley", "Greensleeves"), each labelled with the emotion it clearly carries.
#include <string>
#include <vector>

#include "think2sing/lyrics/emotion.h"

namespace t2s {

struct BankLine {
  std::string text;
  Emotion emotion;
  std::string source;  // "original" or the public-domain song's title
};

const std::vector<BankLine>& lyric_bank();

}  // namespace t2s
