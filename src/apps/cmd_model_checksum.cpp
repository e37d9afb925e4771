// nctd model-checksum: gives model files written before model files carried a
// checksum of their tensors (issue 31, item 21; the shipped models/ were) that
// checksum, re-saving them with every tensor verified unchanged; a file that
// has one is verified. The work is LibTorch's, through the torch plugin.
#include <fmt/core.h>

#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "core/errors.h"
#include "learn/torch_plugin.h"

namespace nctd::cli {

Action add_model_checksum_command(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "model-checksum",
      "Give model files (best.pt, last.pt, baseline.pt of nctd train) written before model files recorded a\n"
      "CRC-32 of their tensors that checksum, so that damage is refused on load (exit 2 naming the file). Each\n"
      "file is loaded, saved again beside itself with the same meta, weights and optimiser state plus their\n"
      "CRC-32s, loaded back and compared with the first load tensor by tensor, bitwise, and only then renamed\n"
      "over the file (atomic). A file that records its checksums is verified and left as it is. Exit 0 when\n"
      "every file is done, 2 at the first that is no model file or fails its checksum (the others before it are\n"
      "done). docs/LEARNED_POLICY.md");
  cmd->add_option("files", *files, "model files")->required();
  return [files] {
    const learn::TorchPlugin& plugin = learn::torch_plugin();
    for (const std::string& f : *files) fmt::print("{}\n", plugin.add_model_checksum(f));
    return int(kExitOk);
  };
}

}  // namespace nctd::cli
