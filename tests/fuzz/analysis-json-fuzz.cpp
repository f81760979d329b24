// libFuzzer target: the JSON documents think2sing reads back: acoustic thresholds (--thresholds,
// the index's and the model's thresholds.json), a dataset clip record (clip.json) and a model
// config (a checkpoint's header). No reader of analysis.json exists (it is an output only); these are
// the JSON inputs. Whatever parses as JSON goes to each reader: a UserError is the expected answer,
// anything else (a nlohmann type_error escaping, a crash) is a finding.
#include <nlohmann/json.hpp>

#include "fuzz-support.h"
#include "think2sing/audio/acoustic-descriptors.h"
#include "think2sing/core/error.h"
#include "think2sing/dataset/clip-record.h"
#include "think2sing/model/model-config.h"

using namespace t2s;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = nlohmann::json::parse(fuzz::as_text(data, size), nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    (void)thresholds_from_json(j, "fuzz.json");
  } catch (const UserError&) {
  }
  try {
    const ClipRecord r = clip_record_from_json(j, "fuzz.json");
    (void)clip_record_from_json(clip_record_json(r), "written.json");  // must not throw
  } catch (const UserError&) {
  }
  try {
    (void)model_config_from_json(j);
  } catch (const UserError&) {
  }
  return 0;
}
