// libFuzzer target: the checkpoint container (model/checkpoint-file.h: magic, version, sizes, CRC,
// JSON header) and the model config in its header. The libtorch archive inside is opaque bytes
// here (torch::load is not fuzzed: libtorch is not built with the sanitizers). A UserError, or a
// nlohmann exception from the header (Generator::load turns those into an InputError), is the
// expected answer; anything else is a finding.
#include <nlohmann/json.hpp>

#include "fuzz-support.h"
#include "think2sing/core/error.h"
#include "think2sing/model/checkpoint-file.h"
#include "think2sing/model/model-config.h"

using namespace t2s;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CheckpointFile f;
  try {
    f = read_checkpoint_file(fuzz::as_file(data, size, ".t2s"));
  } catch (const UserError&) {
    return 0;
  }
  try {
    (void)model_config_from_json(f.header.at("config"));
  } catch (const UserError&) {
  } catch (const nlohmann::json::exception&) {
  }
  return 0;
}
