#pragma once
// Checks shared by the exporters: does a motion drive this head?
#include <string>
#include <vector>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

// Throws UserError when the motion has more expression coefficients than the head, or names its
// coefficients differently from the head (a motion made for another head).
void check_motion_for_head(const MotionSequence& motion, const HeadModel& head);

// The names of the motion's E coefficients: the head's ARKit names, else exp_000, exp_001, ...
std::vector<std::string> expression_target_names(const MotionSequence& motion, const HeadModel& head);

}  // namespace t2s
