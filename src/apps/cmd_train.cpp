// nctd train: supervised training of the learned dispatcher (issue 9, paper
// Algorithm 2) on label sets from `nctd label`. The work is LibTorch's,
// reached through the torch plugin (learn/torch_plugin.h); this file turns
// flags into a learn::TrainRequest and prints progress.
#include <fmt/core.h>

#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/stop_signals.h"
#include "core/errors.h"
#include "engine/options.h"
#include "engine/registry.h"
#include "learn/torch_plugin.h"

namespace nctd::cli {

Action add_train_command(CLI::App& app) {
  struct Args {
    learn::TrainRequest request;
    std::string seed = "1";
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  learn::TrainRequest& r = args->request;
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Train the learned dispatcher (paper Algorithm 2, SPEC §4) on label sets from `nctd label`: teacher\n"
      "forcing along each label's sequence, cross-entropy averaged over B x T, Adam; batches hold days of one N.\n"
      "After every epoch: a validation pass on held-out days (teacher-forcing loss; greedy decoding + Algorithm 3:\n"
      "Viol.% and OT / the labels' OT), then checkpoints in --dir: last.pt (weights, optimiser, position; rerun\n"
      "the same command to continue after Ctrl-C or a crash, the curve continues exactly), best.pt (the best\n"
      "validation so far, fewest violations then lowest OT: the model for `nctd solve --method model --model`),\n"
      "curve.csv (one row per epoch) and config.json. Every file is written atomically. Progress and ETA on\n"
      "stderr. Device: CUDA when LibTorch has it and a GPU is present, else the CPU. docs/LEARNED_POLICY.md\n"
      "Exit 0 done, 5 interrupted (rerun to continue), 2 bad input.");
  cmd->add_option("labels", r.label_sets, "label sets (nctd-labels/1) to learn from")->required();
  cmd->add_option("--valid", r.valid_sets,
                  "a held-out label set for validation; repeat for more (default: every 20th training day)")
      ->allow_extra_args(false);
  cmd->add_option("-d,--dir", r.directory, "the run's directory (created; holds last.pt, best.pt, curve.csv)")
      ->required();
  cmd->add_option("--epochs", r.epochs, "epochs in all (a resumed run may be given more)")->capture_default_str();
  cmd->add_option("--batch", r.batch, "days per batch")->capture_default_str();
  cmd->add_option("--lr", r.learning_rate, "Adam's learning rate")->capture_default_str();
  cmd->add_option("--d-h", r.d_h, "embedding width (the paper: 64, 128 or 256)")->capture_default_str();
  cmd->add_option("--layers", r.layers, "encoder layers L")->capture_default_str();
  cmd->add_option("--heads", r.heads, "attention heads")->capture_default_str();
  cmd->add_option("--ff-hidden", r.ff_hidden, "feed-forward hidden width")->capture_default_str();
  cmd->add_option("--inc-width", r.inc_width,
                  "users whose incompatibility rows the model reads (default: the largest N of the labels)");
  cmd->add_option("--seed", args->seed, "seed of the initial weights and the batch order")->capture_default_str();
  cmd->add_option("--threads", r.threads, "LibTorch threads (0: one per core)")->capture_default_str();
  cmd->add_flag("--force", r.force, "start afresh even where --dir holds a run (its files are replaced)");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");

  return [args] {
    learn::TrainRequest& req = args->request;
    req.seed = std::get<uint64_t>(engine::parse_option(*engine::find_option("seed"), args->seed));
    if (req.threads < 0) throw InputError("--threads", "0 (one per core) or more");
    if (!args->quiet) req.on_message = [](const std::string& line) { fmt::print(stderr, "{}\n", line); };
    learn::TrainSummary s;
    {
      StopSignals signals;  // before LibTorch starts its threads, so that they inherit the blocked signals
      req.interrupt = interrupt_flag();
      s = learn::torch_plugin().train(req);
    }
    if (s.interrupted) return int(kExitInterrupted);
    if (!args->quiet && !s.history.empty()) {
      const learn::EpochFigures& best = s.history.at(static_cast<size_t>(s.best_epoch - 1));
      fmt::print(stderr, "train: done, {} epochs; best epoch {} (Viol. {:.1f}%, OT ratio {:.4f}): {}/best.pt\n",
                 s.history.size(), s.best_epoch, best.valid_viol_pct, best.valid_ot_ratio, req.directory);
    }
    return int(kExitOk);
  };
}

}  // namespace nctd::cli
