// nctd train: supervised training of the learned dispatcher (issue 9, paper
// Algorithm 2) on label sets from `nctd label`, or (--algo am|pomo|amdkd) the
// paper's RL baselines on days generated on the fly (issue 12). The work is
// LibTorch's, reached through the torch plugin (learn/torch_plugin.h); this
// file turns flags into a learn::TrainRequest or RlTrainRequest and prints
// progress.
#include <fmt/core.h>

#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/stop_signals.h"
#include "core/errors.h"
#include "engine/options.h"
#include "engine/registry.h"
#include "gen/generate.h"
#include "learn/torch_plugin.h"

namespace nctd::cli {

Action add_train_command(CLI::App& app) {
  struct Args {
    learn::TrainRequest request;
    learn::RlTrainRequest rl;
    std::string algo = "supervised";
    std::string seed = "1";
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  learn::TrainRequest& r = args->request;
  learn::RlTrainRequest& rl = args->rl;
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
      "--algo am|pomo|amdkd trains the paper's RL baselines instead, on --family days generated on the fly\n"
      "(no labels; --steps steps of --batch days per epoch; docs/RL_BASELINES.md): am REINFORCE with a greedy\n"
      "rollout baseline (t-test switch, EMA warm-up) and a --vehicle-penalty; pomo every first user, shared\n"
      "baseline; amdkd a student distilled from --teacher models (am runs on other families). Same files and\n"
      "resume; baseline.pt holds the rollout baseline. Use with nctd solve --method am|pomo|amdkd --model.\n"
      "Exit 0 done, 5 interrupted (rerun to continue), 2 bad input.");
  cmd->add_option("--algo", args->algo, "supervised (label sets) | am | pomo | amdkd")->capture_default_str();
  cmd->add_option("labels", r.label_sets, "label sets (nctd-labels/1) to learn from (supervised only)");
  cmd->add_option("--valid", r.valid_sets,
                  "a held-out label set for validation; repeat for more (default: every 20th training day)")
      ->allow_extra_args(false);
  cmd->add_option("-d,--dir", r.directory, "the run's directory (created; holds last.pt, best.pt, curve.csv)")
      ->required();
  cmd->add_option("--epochs", r.epochs, "epochs in all (a resumed run may be given more)")->capture_default_str();
  cmd->add_option("--batch", r.batch,
                  "days per batch (rl: per step; default 32, pomo 8, each rolled out from every first user)")
      ->capture_default_str();
  cmd->add_option("--lr", r.learning_rate, "Adam's learning rate")->capture_default_str();
  cmd->add_option("--d-h", r.d_h, "embedding width (the paper: 64, 128 or 256)")->capture_default_str();
  cmd->add_option("--layers", r.layers, "encoder layers L")->capture_default_str();
  cmd->add_option("--heads", r.heads, "attention heads")->capture_default_str();
  cmd->add_option("--ff-hidden", r.ff_hidden, "feed-forward hidden width")->capture_default_str();
  CLI::Option* inc_width = cmd->add_option(
      "--inc-width", r.inc_width,
      "the paper's form: users whose incompatibility rows the model reads (default: the largest N of the labels)");
  cmd->add_flag("--inc-all", r.inc_all,
                "every user's incompatible pairs, at any N: a learned attention bias on each pair in every encoder "
                "layer and the blocked users' mean embedding in the decoder (instead of --inc-width rows)")
      ->excludes(inc_width);
  cmd->add_flag("--fleet-context", r.fleet_context,
                "the fleet-aware decoder state: the paper's 5 values plus slack to the on-board deadline, the open "
                "vehicle's seats and the seats left after it (docs/LEARNED_POLICY.md)");
  cmd->add_option("--seed", args->seed, "seed of the initial weights and the batch order")->capture_default_str();
  cmd->add_option("--threads", r.threads, "LibTorch threads (0: one per core)")->capture_default_str();
  cmd->add_flag("--force", r.force, "start afresh even where --dir holds a run (its files are replaced)");
  // The RL baselines' own settings.
  cmd->add_option("--family", rl.family, std::string("rl: the generated days' family (") + gen::kFamilyNames + ")")
      ->capture_default_str();
  cmd->add_option("-n,--users", rl.users, "rl: users per generated day")->capture_default_str();
  cmd->add_option("--vehicles", rl.vehicles, "rl: vehicles per day (0: the generator's, the paper's table)")
      ->capture_default_str();
  cmd->add_option("--steps", rl.steps_per_epoch, "rl: optimiser steps per epoch")->capture_default_str();
  cmd->add_option("--eval-days", rl.eval_days, "rl: days of the rollout baseline's t-test (am, amdkd)")
      ->capture_default_str();
  cmd->add_option("--valid-days", rl.valid_days, "rl: validation days (seeds 900001..)")->capture_default_str();
  cmd->add_option("--vehicle-penalty", rl.vehicle_penalty,
                  "rl: cost per route beyond the fleet and per unrouted user (am, amdkd; pomo: none)")
      ->capture_default_str();
  cmd->add_option("--ema-beta", rl.ema_beta, "rl: the warm-up epoch's moving-average baseline")->capture_default_str();
  cmd->add_option("--clip", rl.clip_norm, "rl: gradient-norm clip")->capture_default_str();
  cmd->add_option("--teacher", rl.teachers, "amdkd: a teacher model (an am run on one family); repeat for each");
  cmd->add_option("--rl-weight", rl.rl_weight, "amdkd: weight of the RL term (the KL term gets the rest)")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");

  return [args, cmd] {
    learn::TrainRequest& req = args->request;
    req.seed = std::get<uint64_t>(engine::parse_option(*engine::find_option("seed"), args->seed));
    if (req.threads < 0) throw InputError("--threads", "0 (one per core) or more");
    if (!args->quiet) req.on_message = [](const std::string& line) { fmt::print(stderr, "{}\n", line); };
    if (args->algo != "supervised") {
      if (!req.label_sets.empty() || !req.valid_sets.empty())
        throw InputError("labels", "--algo " + args->algo + " trains on generated days and reads no label sets");
      if (req.inc_width < 0) throw InputError("--inc-width", "0 (the users) or more");
      learn::RlTrainRequest& q = args->rl;
      q.algo = args->algo;
      q.directory = req.directory;
      q.d_h = req.d_h;
      q.layers = req.layers;
      q.heads = req.heads;
      q.ff_hidden = req.ff_hidden;
      q.inc_width = req.inc_width;
      q.inc_all = req.inc_all;
      q.fleet_context = req.fleet_context;
      q.epochs = req.epochs;
      q.batch = cmd->count("--batch") ? req.batch : (q.algo == "pomo" ? 8 : 32);
      q.learning_rate = req.learning_rate;
      q.seed = req.seed;
      q.threads = req.threads;
      q.force = req.force;
      q.on_message = req.on_message;
      learn::RlTrainSummary s;
      {
        StopSignals signals;
        q.interrupt = interrupt_flag();
        s = learn::torch_plugin().train_rl(q);
      }
      if (s.interrupted) return int(kExitInterrupted);
      if (!args->quiet && !s.history.empty()) {
        const learn::RlEpochFigures& best = s.history.at(static_cast<size_t>(s.best_epoch - 1));
        fmt::print(stderr,
                   "train: done, {} epochs; best epoch {} (Viol. {:.1f}% after repair, mean OT {:.4f}): {}/best.pt\n",
                   s.history.size(), s.best_epoch, best.valid_viol_repair_pct, best.valid_ot, q.directory);
      }
      return int(kExitOk);
    }
    for (const char* flag : {"--family", "--users", "--vehicles", "--steps", "--eval-days", "--valid-days",
                             "--vehicle-penalty", "--ema-beta", "--clip", "--teacher", "--rl-weight"})
      if (cmd->count(flag)) throw InputError(flag, "applies to --algo am, pomo or amdkd only");
    if (req.label_sets.empty()) throw InputError("labels", "supervised training needs label sets (nctd label)");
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
