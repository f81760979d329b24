// think2sing lips: does the mouth sing the words? Lip metrics of a motion against phone labels.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "options.h"
#include "think2sing/core/atomic-file.h"
#include "think2sing/eval/lip-articulation.h"
#include "think2sing/motion/motion-file.h"

namespace t2s::cli {
namespace {
struct LipsOptions {
  std::string motion;
  std::string phones;
  double offset = 0.0;
  std::string json;
};

void run_lips(const LipsOptions& o) {
  const MotionSequence motion = read_motion(o.motion);
  const auto phones = read_phone_labels(o.phones, o.offset);
  const LipMetrics m = lip_metrics(motion, phones);
  const nlohmann::json j = {{"motion", o.motion},
                            {"phones", o.phones},
                            {"bilabials", m.bilabials},
                            {"bilabials_closed", m.closed},
                            {"bilabial_closure", m.bilabial_closure},
                            {"rounded_spread", m.rounded_spread},
                            {"open_close", m.open_close},
                            {"aperture_r", m.aperture_r},
                            {"vowel_peak_aperture_median", m.vowel_peak_median},
                            {"jaw_open_peak_median", m.jaw_open_peak_median}};
  if (!o.json.empty()) write_file_atomic(o.json, j.dump(2) + "\n");
  std::cout << fmt::format("bilabial closure {}/{} = {:.3f}  rounded/spread {:.2f}  open/close {:.2f}  aperture r {:.3f}  "
                           "JawOpen vowel-peak median {:.3f}\n",
                           m.closed, m.bilabials, m.bilabial_closure, m.rounded_spread, m.open_close, m.aperture_r,
                           m.jaw_open_peak_median);
}
}  // namespace

void add_lips_command(CLI::App& root, CommandRegistry& registry) {
  auto o = std::make_shared<LipsOptions>();
  auto* cmd = root.add_subcommand("lips", "Lip metrics of a motion against phone labels: bilabial closure, rounded/spread, "
                                          "open/close, aperture r (docs/METRICS.md)");
  add_motion_input(cmd, &o->motion);
  cmd->add_option("--phones", o->phones, "Phone labels: HTS .lab (100 ns) or 'start end phone' lines in seconds")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--offset", o->offset, "Seconds subtracted from every label time (labels of a longer source)")
      ->default_val(0.0);
  cmd->add_option("--json", o->json, "Also write the figures as JSON");
  registry.add(cmd, [o] { run_lips(*o); });
}

}  // namespace t2s::cli
