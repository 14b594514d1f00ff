// The gait job's --set overrides and its name (optim/gait/gait_job.h).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "optim/gait/gait_job.h"
#include "scratch_files.h"
#include "wormtune/config_yaml.h"

namespace wormtune {
namespace {

using ::testing::HasSubstr;

const std::string kJob = "model:\n  body: {segments: 6}\nschedule: {per_wave: 3, anchors: 1}\nknots: 20\n";

std::string error_of(const std::vector<std::string>& sets) {
  try {
    parse_gait_job(kJob, "job.yaml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return "";
}

TEST(GaitJobSet, SetOverridesTheJobsKeysAndTheModelsConfigKeys) {
  const GaitJob job = parse_gait_job(kJob, "job.yaml",
                                     {"knots=30", "model.sim.dt_max_s=5e-4", "model.sim.control_dt_s=5e-4",
                                      "objective=min_positive_work", "sweep.speeds_mps=[0.02, 0.04]", "name=other"});
  EXPECT_EQ(job.spec.schedule.knots, 30);
  EXPECT_EQ(job.model.sim.dt_max_s, 5e-4);
  EXPECT_EQ(job.model.body.segments, 6);  // the file's, beside the set's
  EXPECT_EQ(job.sweep_speeds_mps, (std::vector<double>{0.02, 0.04}));
  EXPECT_EQ(job.name, "other");
  EXPECT_EQ(parse_gait_job(kJob, "job.yaml", {"knots=30", "knots=40"}).spec.schedule.knots, 40);  // the last wins
}

// run_time_limit_s (under MPI, how long a run may take): a key of the file, or a --set; none
// by default (--run-time-limit's 600 s then).
TEST(GaitJobSet, TheRunTimeLimitIsAKey) {
  EXPECT_FALSE(parse_gait_job(kJob, "job.yaml").run_time_limit_s.has_value());
  EXPECT_EQ(parse_gait_job(kJob + "run_time_limit_s: 30\n", "job.yaml").run_time_limit_s, 30.0);
  EXPECT_EQ(parse_gait_job(kJob, "job.yaml", {"run_time_limit_s=2.5"}).run_time_limit_s, 2.5);
  try {
    parse_gait_job(kJob + "run_time_limit_s: -1\n", "job.yaml");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("job.yaml:5: run_time_limit_s: expected a time in (0, 1e9] s, got '-1'"));
  }
}

TEST(GaitJobSet, ErrorsNameTheSet) {
  EXPECT_THAT(error_of({"knots=2"}), HasSubstr("job.yaml, --set knots=2: knots: must be in [3 per_wave, 2000]"));
  EXPECT_THAT(error_of({"knots=many"}), HasSubstr("job.yaml, --set knots=many: knots: wrong type"));
  EXPECT_THAT(error_of({"knotz=20"}), HasSubstr("job.yaml, --set knotz=20: knotz: unknown key (did you mean 'knots'?); allowed at the top"));
  EXPECT_THAT(error_of({"knots"}), HasSubstr("job.yaml, --set knots: expected dotted.key=value"));
  EXPECT_THAT(error_of({"frequency.Hz=100"}), HasSubstr("job.yaml, --set frequency.Hz=100: frequency: needs"));
  EXPECT_THAT(error_of({"model.sim.dt_max_s=-1"}),
              HasSubstr("job.yaml, --set model.sim.dt_max_s=-1: sim.dt_max_s: must be a finite number > 0"));
  EXPECT_THAT(error_of({"model.controller.type=shc"}), HasSubstr("--set model.controller.type=shc: model.controller: unknown key"));
  EXPECT_THAT(error_of({"schedule={per_wave: 2}"}), HasSubstr("--set schedule={per_wave: 2}: schedule.per_wave"));
  EXPECT_THAT(error_of({"knots=30", "replay.periods=0"}), HasSubstr("--set replay.periods=0: replay.periods"));
  EXPECT_THAT(error_of({"run_time_limit_s=0"}),
              HasSubstr("job.yaml, --set run_time_limit_s=0: run_time_limit_s: expected a time in (0, 1e9] s"));
  // A --set objective that needs a speed the file does not give names itself.
  EXPECT_THAT(error_of({"objective=min_positive_work"}),
              HasSubstr("job.yaml, --set objective=min_positive_work: objective: a min_* objective needs speed_mps"));
  // Of two --sets of a key the last took effect, and is named.
  EXPECT_THAT(error_of({"knots=30", "knots=2"}), HasSubstr("job.yaml, --set knots=2: knots: must be in"));
  EXPECT_THAT(error_of({"frequency.Hz=100", "frequency={Hz: 200}"}), HasSubstr("--set frequency={Hz: 200}: frequency"));
  // An error about a key no --set touched keeps the file's line.
  try {
    parse_gait_job(kJob + "bounds: {force_min_N: 60}\n", "job.yaml", {"knots=30"});
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("job.yaml:5: bounds.force_min_N"));
  }
}

TEST(GaitJobSet, TheNameDefaultsToTheJobFilesStem) {
  const auto dir = testing_support::scratch_dir("gait_job");
  std::ofstream(dir / "my_gait.yaml") << kJob;
  EXPECT_EQ(load_gait_job(dir / "my_gait.yaml").name, "my_gait");
  std::ofstream(dir / "named.yaml") << kJob << "name: elsewhere\n";
  EXPECT_EQ(load_gait_job(dir / "named.yaml").name, "elsewhere");
}

// The name is a directory under results/gait/: ".." would write into results/ itself, and
// an empty --set name= (a YAML null) into results/gait/null.
TEST(GaitJobSet, TheNameIsAPlainDirectoryName) {
  EXPECT_THAT(error_of({"name=.."}), HasSubstr("job.yaml, --set name=..: name: only letters, digits"));
  EXPECT_THAT(error_of({"name="}), HasSubstr("job.yaml, --set name=: name: expected a non-empty string"));
  EXPECT_THAT(error_of({"name=a/b"}), HasSubstr("--set name=a/b: name: only letters"));
  try {
    parse_gait_job(kJob + "name: ~\n", "job.yaml");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("job.yaml:5: name: expected a non-empty string"));
  }
  for (const char* stem : {".", ".."}) {  // the stems of job files named "..yaml" and "...yaml"
    EXPECT_THROW(parse_gait_job(kJob, "job.yaml", {}, stem), ConfigError) << stem;
  }
  EXPECT_EQ(parse_gait_job(kJob, "job.yaml", {"name=paper-2_b"}).name, "paper-2_b");
}

}  // namespace
}  // namespace wormtune
