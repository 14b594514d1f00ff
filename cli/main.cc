// wormtune: the command-line tool. It parses arguments and hands over to the chosen
// subcommand (cmd_<name>.cc); errors become exit codes here, in one place.
#include <algorithm>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "optim/run/interrupt.h"
#include "wormtune/config_yaml.h"
#ifdef WORMTUNE_MPI
#include "optim/run/mpi_pool.h"
#endif

namespace {

using namespace wormtune::cli;

int run_command(const Command& command) {
  try {
    return command.run();
  } catch (const wormtune::Interrupted&) {
    // The job stopped where its files stay whole (optim/run/interrupt.h).
    std::cerr << "interrupted: run the same command again to resume\n";
    return kExitInterrupted;
  } catch (const wormtune::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitUsage;
#ifdef WORMTUNE_MPI
  } catch (const wormtune::MpiFault&) {
    return kExitError;  // rank 0 printed the error as the fault came
#endif
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitError;
  }
}

#ifdef WORMTUNE_MPI
const std::string kVersion = std::string(WORMTUNE_VERSION) + " (with " + wormtune::mpi_library_version() + ")";
#else
const std::string kVersion = std::string(WORMTUNE_VERSION) + " (without MPI)";
#endif

// The commands that stop cleanly at SIGINT and SIGTERM (optim/run/interrupt.h).
bool stops_cleanly(const std::string& name) {
  for (const char* job : {"simulate", "reproduce", "tune", "fit-sine", "gait", "sweep"})
    if (name == job) return true;
  return false;
}

#if defined(__linux__) && defined(__GLIBC__)
// Caught before main too: glibc runs the executable's .preinit_array before the shared
// libraries' static constructors (some 70 ms, libpagmo's the longest), in which a signal
// would otherwise end the process with its default action (143, nothing written).
void catch_before_constructors(int, char**, char**) { wormtune::catch_interrupts(); }
[[gnu::section(".preinit_array"), gnu::used]] void (*preinit)(int, char**, char**) = catch_before_constructors;
#endif

}  // namespace

int main(int argc, char** argv) {
  // Caught from the first moment (before main on glibc, above; MPI's start takes a while):
  // a signal until the command is known is kept for a command that stops cleanly and
  // delivered to any other that runs (one that ends at once, as --help, just ends).
  wormtune::catch_interrupts();
#ifdef WORMTUNE_MPI
  // Under mpirun or srun, the ranks but 0 only simulate what rank 0 hands them.
  wormtune::MpiSession mpi(argc, argv);
  if (mpi.worker()) return mpi.serve();  // keeps them caught: a signal abandons its runs
#endif
  CLI::App app{
      "wormtune simulates soft, earthworm-like robots crawling through pipes (after\n"
      "Daltorio et al. 2013): a chain of rhombus segments driven by a clipped sine (A), a\n"
      "stable heteroclinic channel (B, C with contact feedback), a force table (playback)\n"
      "or a closed-loop follower of a no-slip gait (D), in Coulomb contact with the pipe\n"
      "wall. It reports speed, slip loss, cost of transport, contact forces, energies.",
      "wormtune"};
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);
  app.fallthrough();  // the options below may follow the command too
  double run_time_limit_s = kDefaultRunTimeLimit_s;
  CLI::Option* run_time_limit = app.add_option("--run-time-limit", run_time_limit_s,
                 "under MPI: the seconds one run may take on any rank; a run past it is abandoned "
                 "and the job ends, as it does when a rank returns nothing within its batch's runs' "
                 "limits (dead or hung); finished runs are kept (rerun to resume); overrides a "
                 "job's run_time_limit_s")
      ->check(CLI::Validator(
          [](const std::string& text) {
            double v = 0;  // stays 0 for a text that is no number, NaN fails the test too
            try { v = std::stod(text); } catch (const std::exception&) {}
            return v > 0 && v <= 1e9 ? std::string() : "must be a number of seconds in (0, 1e9]";
          },
          "(0, 1e9]"))
      ->type_name("S")
      ->capture_default_str();
  app.footer(
      "Run 'wormtune COMMAND --help' for a command's options, exit codes and files; the\n"
      "config keys are in docs/configuration.md and in 'wormtune config --defaults'. Example:\n"
      "  wormtune simulate my.yaml --set controller.type=shc --out results/shc\n"
      "\n"
      "Exit codes: 0 ok; 1 another error (e.g. a file could not be written); 2 bad\n"
      "arguments or an invalid config (the message names the file and the key); 3 a\n"
      "simulation failed (its summary.json says why); 130 interrupted (SIGINT or SIGTERM:\n"
      "simulate, reproduce, tune, fit-sine, gait and sweep stop with their files whole; run\n"
      "the same command again to resume; under mpirun too, though mpirun itself exits 1 when\n"
      "it is the one signalled: docs/cluster.md).\n"
      "\n"
      "On a cluster: mpirun -np N wormtune reproduce|tune|fit-sine|sweep|gait ... runs the\n"
      "simulations on N ranks (--jobs threads each; gait, which has no --jobs, one),\n"
      "rank 0 writing every file; the outputs are bit-identical to one process's (gait's\n"
      "Ipopt solves stay on rank 0).\n"
      "See docs/cluster.md.");

  const std::vector<Command> commands = {add_simulate_command(app), add_bench_command(app),
                                         add_shc_analyze_command(app), add_reproduce_command(app),
                                         add_gait_command(app), add_compare_command(app),
                                         add_fit_sine_command(app), add_tune_command(app),
                                         add_config_command(app),
                                         add_sweep_command(app)};
  // CLI11 would say only "A subcommand is required" for a misspelt command.
  std::vector<std::string> names;
  for (const Command& command : commands) names.push_back(command.app->get_name());
  if (argc > 1 && argv[1][0] != '-' && std::find(names.begin(), names.end(), argv[1]) == names.end()) {
    std::string list;
    for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
    // Shards merge by the unsharded command itself (docs/cluster.md), which a user may look for.
    const std::string merge = std::string(argv[1]) == "merge"
                                  ? "; to merge the shards of a plan or a sweep, run the same command without --shard"
                                  : "";
    std::cerr << "error: unknown command '" << argv[1] << "'" << wormtune::did_you_mean(argv[1], names) << merge
              << "; the commands are " << list << " (wormtune --help)\n";
    return kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and --version exit 0; every other parse error is a usage error.
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (run_time_limit->count() > 0) run_time_limit_option() = run_time_limit_s;
  use_run_time_limit(std::nullopt);
  for (const Command& command : commands) {
    if (!command.app->parsed()) continue;
    if (!stops_cleanly(command.app->get_name())) wormtune::release_interrupts();
    return run_command(command);
  }
  return kExitUsage;  // unreachable: parsing requires one subcommand
}
