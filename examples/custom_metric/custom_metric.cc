// A batch of simulations with a metric of its own, built against an installed wormtune:
// controller A's frequency swept in a config's pipe on wormtune's shared runner (two
// threads, nothing written), each run scored by the distance it covers per kilojoule of
// positive actuator work (what a motor that cannot recover energy supplies), a figure
// wormtune itself does not report.
//
//   custom_metric CONFIG.yaml [DURATION_S]
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "optim/run/runner.h"
#include "wormtune/config_yaml.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: custom_metric CONFIG.yaml [DURATION_S]\n");
    return 2;
  }
  const std::string duration = argc > 2 ? argv[2] : "6";
  const std::vector<std::string> frequencies = {"0.5", "0.95", "1.5"};
  try {
    std::vector<wormtune::RunSpec> runs;
    for (const std::string& hz : frequencies) {
      // The overrides `wormtune simulate --set` takes, checked as the config's own keys.
      const std::vector<std::string> overrides = {"controller.type=sine", "controller.sine.frequency_Hz=" + hz,
                                                  "sim.duration_s=" + duration};
      runs.push_back({"f" + hz, hz + " Hz", wormtune::load_config(argv[1], overrides)});
    }
    wormtune::RunnerOptions options;
    options.jobs = 2;
    options.write_files = false;  // in memory: the summaries are all this study needs
    const std::vector<wormtune::RunOutcome> outcomes = wormtune::run_all(runs, options);

    std::printf("frequency_Hz  speed_mm_s  positive_work_J  metres_per_kJ\n");
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const nlohmann::json& s = outcomes[i].summary;
      if (!outcomes[i].ok()) {
        std::fprintf(stderr, "%s: %s\n", runs[i].title.c_str(), s.value("reason", "failed").c_str());
        return 3;
      }
      const double distance = s["distance_m"].get<double>();
      const double work = s["actuator_positive_work_J"].get<double>();
      std::printf("%12s  %10.1f  %15.2f  %13.2f\n", frequencies[i].c_str(),
                  s["speed_mps"].get<double>() * 1e3, work, distance / work * 1e3);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
