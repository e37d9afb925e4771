// nctd generate: reproducible instances (SPEC §5), one file or a directory of them.
#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "apps/commands.h"
#include "apps/instance_options.h"
#include "apps/output_options.h"
#include "core/errors.h"
#include "core/fmt_detail.h"
#include "core/limits.h"
#include "gen/generate.h"
#include "io/instance_json.h"

namespace nctd::cli {

namespace {

// Checked here rather than by CLI11's Range, which lets NaN through and
// names the long flag only.
void check_size_options(int users, double side_km) {
  if (users < 1 || users > limits::kMaxUsers)
    throw InputError("-n", "must be in [1, " + std::to_string(limits::kMaxUsers) + "] users, got " +
                               std::to_string(users) +
                               " (nctd's limit: the feasibility proof is an O(N^2) cheapest insertion, "
                               "about 5 s at the limit; docs/RELIABILITY.md)");
  if (!(std::isfinite(side_km) && side_km > 0 && side_km <= limits::kMaxPlanarKm))
    throw InputError("--side-km", "must be a number in (0, " + detail::fmtnum(limits::kMaxPlanarKm) + "] km, got " +
                                      detail::fmtnum(side_km));
}

}  // namespace

Action add_generate_command(CLI::App& app) {
  struct Args {
    std::string family = "maebashi-sim", output, dir;
    int users = 20, count = 1, vehicles = 0;
    std::string seed = "1";  // parsed like solve's --seed (no wrapping)
    double side_km = 12;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "generate",
      "Generate reproducible, feasible instances (SPEC §5): 'uniform' (planar square), 'clustered' (planar,\n"
      "homes around a few centres), 'maebashi-sim' or 'sakai-sim' (simulated homes on real town centroids), "
      "'valley-sim' (an invented\n"
      "valley town, held out from every training set). One file "
      "with -o, or --count files into --dir\n"
      "(instance i uses seed + i). See docs/GENERATORS.md for the attribute choices.");
  cmd->add_option("--family", args->family, gen::kFamilyNames)->capture_default_str();
  cmd->add_option("-n,--users", args->users, "users per instance (at most " + std::to_string(limits::kMaxUsers) + ")")
      ->capture_default_str();
  cmd->add_option("--vehicles", args->vehicles, "vehicles, at most -n (default: paper table, or ceil(N/4))");
  cmd->add_option("--seed", args->seed, "seed of the (first) instance, 0 .. 2^64-1")->capture_default_str();
  cmd->add_option("--count", args->count, "number of instances (with --dir)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--side-km", args->side_km, "square side for 'uniform' and 'clustered'")->capture_default_str();
  CLI::Option* output = cmd->add_option("-o,--output", args->output, "write one instance here ('-' for stdout)");
  CLI::Option* dir = cmd->add_option("--dir", args->dir, "write --count instances into this directory as <name>.json");
  return [args, cmd, output, dir] {
    const auto family = gen::parse_family(args->family);
    if (!family) throw InputError("--family", "unknown family \"" + args->family + "\" (" + gen::kFamilyNames + ")");
    if (cmd->count("--side-km") && *family != gen::Family::Uniform && *family != gen::Family::Clustered)
      throw InputError("--side-km",
                       "applies to --family uniform and clustered only (the region presets have fixed extents)");
    check_size_options(args->users, args->side_km);
    if (cmd->count("--vehicles")) check_vehicles_option(args->vehicles, args->users);
    const uint64_t seed = parse_first_seed(args->seed, args->count);
    if ((output->count() > 0) == (dir->count() > 0))
      throw InputError("generate", "give exactly one of -o FILE or --dir DIR");
    if (output->count() && args->count != 1) throw InputError("--count", "needs --dir (one file holds one instance)");

    // Every file is checked before the first instance is generated.
    std::vector<io::OutputTarget> targets;
    if (auto one = given_output(*output, "-o", args->output, {})) {
      targets.push_back(std::move(*one));
    } else {
      io::prepare_output_directory("--dir", args->dir);
      for (int i = 0; i < args->count; ++i) {
        const std::string name = gen::instance_name(*family, args->users, seed + static_cast<uint64_t>(i));
        targets.emplace_back("--dir", (std::filesystem::path(args->dir) / (name + ".json")).string(),
                             std::vector<std::string>{}, io::OutputTarget::Stdout::Refused);
      }
    }

    gen::GenerateOptions opt;
    opt.family = *family;
    opt.users = args->users;
    if (args->vehicles > 0) opt.vehicles = args->vehicles;
    opt.side_km = args->side_km;
    for (int i = 0; i < args->count; ++i) {
      opt.seed = seed + static_cast<uint64_t>(i);
      const InstanceSpec spec = gen::generate(opt);
      targets[i].write(io::instance_to_json(spec).dump(2) + "\n");
      if (!targets[i].is_stdout())
        fmt::print(stderr, "wrote {} ({} users, {} vehicles)\n", targets[i].path(), spec.users.size(),
                   spec.vehicles.size());
    }
    return int(kExitOk);
  };
}

}  // namespace nctd::cli
