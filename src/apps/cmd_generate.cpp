// nctd generate: reproducible instances (SPEC §5), one file or a directory of them.
#include <fmt/core.h>

#include <filesystem>

#include "apps/commands.h"
#include "core/errors.h"
#include "gen/generate.h"
#include "io/files.h"
#include "io/instance_json.h"

namespace nctd::cli {

Action add_generate_command(CLI::App& app) {
  struct Args {
    std::string family = "maebashi-sim", output, dir;
    int users = 20, count = 1, vehicles = 0;
    uint64_t seed = 1;
    double side_km = 12;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "generate",
      "Generate reproducible, feasible instances (SPEC §5): 'uniform' (planar square), 'maebashi-sim' or\n"
      "'sakai-sim' (simulated homes on real town centroids). One file with -o, or --count files into --dir\n"
      "(instance i uses seed + i). See docs/GENERATORS.md for the attribute choices.");
  cmd->add_option("--family", args->family, "uniform | maebashi-sim | sakai-sim")->capture_default_str();
  cmd->add_option("-n,--users", args->users, "users per instance")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--vehicles", args->vehicles, "vehicles (default: paper table, or ceil(N/4))")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", args->seed, "seed of the (first) instance")->capture_default_str();
  cmd->add_option("--count", args->count, "number of instances (with --dir)")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--side-km", args->side_km, "square side for 'uniform'")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("-o,--output", args->output, "write one instance here ('-' for stdout)");
  cmd->add_option("--dir", args->dir, "write --count instances into this directory as <name>.json");
  return [args, cmd] {
    const auto family = gen::parse_family(args->family);
    if (!family) throw InputError("--family", "unknown family \"" + args->family + "\" (uniform, maebashi-sim, sakai-sim)");
    if (cmd->count("--side-km") && *family != gen::Family::Uniform)
      throw InputError("--side-km", "applies to --family uniform only (the region presets have fixed extents)");
    if (args->output.empty() == args->dir.empty()) throw InputError("generate", "give exactly one of -o FILE or --dir DIR");
    if (!args->output.empty() && args->count != 1) throw InputError("--count", "needs --dir (one file holds one instance)");
    gen::GenerateOptions opt;
    opt.family = *family;
    opt.users = args->users;
    if (args->vehicles > 0) opt.vehicles = args->vehicles;
    opt.side_km = args->side_km;
    if (!args->dir.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(args->dir, ec);
      if (ec) throw InputError(args->dir, "cannot create the directory: " + ec.message());
    }
    for (int i = 0; i < args->count; ++i) {
      opt.seed = args->seed + static_cast<uint64_t>(i);
      const InstanceSpec spec = gen::generate(opt);
      const std::string text = io::instance_to_json(spec).dump(2) + "\n";
      if (args->output == "-") {
        fmt::print("{}", text);
      } else {
        const std::string path = args->dir.empty() ? args->output : (std::filesystem::path(args->dir) / (spec.name + ".json")).string();
        io::write_text_file_atomic(path, text);
        fmt::print(stderr, "wrote {} ({} users, {} vehicles)\n", path, spec.users.size(), spec.vehicles.size());
      }
    }
    return int(kExitOk);
  };
}

}  // namespace nctd::cli
