#pragma once
// The synthetic corpus' performer: a stochastic model of a singer's face and head that produces
// the ground-truth motion (t2s-head-v1 parameters at 30 fps) from the score, the rendered vocal
// and each line's emotion.
//
//   jaw and lips   the articulation layer (motion/articulation.h) on Festival's phones at the
//                  score's notes (synth/score.h's score_phones): vowels open with loudness and
//                  pitch, m/b/p seal, f/v roll the lower lip, rounded vowels funnel and pucker
//   eyebrows       raise on upward pitch leaps and loud climaxes, furrow on sad/angry lines
//   smile / frown  follow the line's emotion with onset/offset ramps
//   eyes           widen on loud high climaxes, squint or close on soft sustained notes, blink
//   head           beat-locked nods and sways (speed minima on the beats), turns, tilts at phrase
//                  ends, raises on climaxes, small idle noise
// Every channel is a smoothed target (critically damped second-order response) or a smooth
// oscillation, so nothing is a step function. Deterministic for a given rng state.
#include <random>
#include <vector>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"
#include "think2sing/synth/score.h"
#include "think2sing/synth/singer.h"

namespace t2s {

MotionSequence perform(const Score& score, const ScoreTiming& timing, const std::vector<float>& vocal, int sample_rate,
                       const SingerProfile& singer, const HeadModel& head, std::mt19937_64& rng, float fps = 30.0f);

// Per-line vocal gain (dB) the singer applies for a line's emotion (louder joy/anger, softer
// sadness/tenderness), used when mixing the corpus.
double emotion_gain_db(Emotion emotion, const SingerProfile& singer);

}  // namespace t2s
