#pragma once
// Does the mouth sing the words? Lip metrics of a motion against phone timing (a recording's
// phone labels, or the synthetic corpus's Festival phones), on what a user's avatar receives:
// ARKit JawOpen (the jaw's x rotation / kLiveLinkJawOpenRadians, clamped to [0, 1], as livelink.csv
// writes it) and mouthClose, mouthFunnel, mouthPucker; aperture = JawOpen - mouthClose.
//
//   bilabial closure   share of /m b p/ whose aperture's minimum within the phone +- 30 ms is at
//                      most 25 % of the median vowel-peak aperture (each vowel's largest aperture)
//   rounded / spread   mean funnel + pucker over the frames of /u o/ over that of /i e/
//   open / close       mean JawOpen over the frames of /a/ over that of /i u/
//   aperture r         Pearson r of the per-frame aperture and a phone-class target (open vowel 1,
//                      mid 0.6, close 0.35, other consonants 0.15, bilabials and silence 0) over
//                      the labelled frames
//
// A still mouth scores 0 closure (no vowel peak to close from) and r undefined (reported as 0); a
// constant opening scores ratios of 1. docs/METRICS.md has the formulas.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "think2sing/motion/motion-file.h"

namespace t2s {

struct LabelledPhone {
  double start = 0.0, end = 0.0;  // seconds
  std::string phone;              // as labelled: HTS romaji ("a", "ky", "pau", "cl"), CMU/ARPAbet or IPA
};

enum class PhoneClass { kSilence, kBilabial, kOpen, kMidRounded, kCloseRounded, kMidSpread, kCloseSpread, kConsonant };
PhoneClass phone_class(std::string_view label);

// Phone labels: HTS .lab (integer times in 100 ns; full-context labels give the phone between
// '-' and '+') or text lines "start end phone" in seconds; '#' comments and blank lines skipped.
// `offset_s` is subtracted from every time (labels of a longer source than the excerpt). Throws
// InputError naming the file and line for anything else.
std::vector<LabelledPhone> read_phone_labels(const std::filesystem::path& path, double offset_s = 0.0);
std::vector<LabelledPhone> parse_phone_labels(std::string_view text, const std::string& source, double offset_s = 0.0);

struct LipMetrics {
  int bilabials = 0;             // /m b p/ inside the motion
  int closed = 0;                // of them, closed by the rule above
  double bilabial_closure = 0.0; // closed / bilabials
  double rounded_spread = 0.0;   // 0 when a class has no frame
  double open_close = 0.0;
  double aperture_r = 0.0;
  double vowel_peak_median = 0.0;  // the closure rule's reference aperture
  double jaw_open_peak_median = 0.0;  // median over vowels of each one's largest JawOpen
};

// UserError when the motion lacks the ARKit channels (a FLAME motion) or has no frame.
LipMetrics lip_metrics(const MotionSequence& motion, const std::vector<LabelledPhone>& phones);

}  // namespace t2s
