// The body's step control through simulate(): a step that does not converge is halved, a
// run stops with solver_failure only when even the smallest step fails, and steps in which
// a contact changes mode are retried down to sim.event_dt_s.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/pipe.h"
#include "wormtune/simulate.h"

namespace wormtune {
namespace {

using ::testing::HasSubstr;

// Driven three times harder than the paper's sine, the body meets a contact step that the
// full 1 ms step cannot solve (at 3.076 s here), but half of it can.
Config hard_driven() {
  Config c;
  c.controller.sine.amplitude_N = 200.0;
  c.controller.sine.clip_N = 150.0;
  c.sim.duration_s = 8.0;
  return c;
}

TEST(StepControl, AStepThatDoesNotConvergeIsHalvedAndGrowsBack) {
  const wormtune::Run run = simulate(hard_driven());
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  EXPECT_GE(run.stats.halvings, 1);
  EXPECT_EQ(run.stats.event_refinements, 0);  // events are not localised by default
  EXPECT_LT(run.stats.min_dt_s, hard_driven().sim.dt_max_s);
  EXPECT_GT(run.t_end, 6.0);  // on to the pipe's end
  // After a halving the step grows back: a few extra steps each, not half steps from then on.
  const auto ticks = static_cast<long>(run.ticks.t.size());
  EXPECT_LE(run.stats.steps, ticks + 8 * run.stats.halvings);
}

TEST(StepControl, TheSmallestStepIsTried) {
  Config c = hard_driven();
  c.sim.dt_min_s = c.sim.dt_max_s / 2;  // one halving allowed, and one is what the run needs
  const wormtune::Run run = simulate(c);
  ASSERT_EQ(run.status, RunStatus::ok) << run.reason;
  EXPECT_EQ(run.stats.min_dt_s, c.sim.dt_min_s);
}

TEST(StepControl, ARunFailsOnlyWhenTheSmallestStepFails) {
  Config c = hard_driven();
  c.sim.dt_min_s = c.sim.dt_max_s;  // no halving allowed
  const wormtune::Run run = simulate(c);
  ASSERT_EQ(run.status, RunStatus::solver_failure);
  EXPECT_THAT(run.reason, HasSubstr("the contact step did not converge at t = "));
  EXPECT_THAT(run.reason, HasSubstr("even with the smallest step dt = 0.001 s"));
  EXPECT_EQ(run.stats.halvings, 0);
  EXPECT_LT(run.t_end, 6.0);  // stopped where the halved run went on
}

TEST(StepControl, ContactEventsAreLocalisedDownToTheEventStep) {
  Config c;
  c.pipe = paper_narrowing_pipe();
  c.sim.duration_s = 3.0;
  const wormtune::Run plain = simulate(c);
  c.sim.event_dt_s = c.sim.dt_max_s / 8;
  const wormtune::Run refined = simulate(c);
  ASSERT_EQ(plain.status, RunStatus::ok) << plain.reason;
  ASSERT_EQ(refined.status, RunStatus::ok) << refined.reason;
  EXPECT_EQ(plain.stats.event_refinements, 0);
  EXPECT_EQ(plain.stats.min_dt_s, c.sim.dt_max_s);
  // A step with an event is retried at half the size until it is an eighth of the step (up
  // to three refinements each); the steps after it grow back one level at a time.
  EXPECT_GT(refined.stats.event_refinements, 100);
  EXPECT_EQ(refined.stats.min_dt_s, c.sim.event_dt_s);
  EXPECT_GT(refined.stats.steps, plain.stats.steps + refined.stats.event_refinements / 3);
  EXPECT_LE(refined.stats.steps, plain.stats.steps + 4 * refined.stats.event_refinements);
  // The same gait, localised: the COM travel agrees to a few per cent.
  const double travel = plain.ticks.com.back() - plain.ticks.com.front();
  const double travel_refined = refined.ticks.com.back() - refined.ticks.com.front();
  EXPECT_NEAR(travel_refined, travel, 0.05 * travel);
}

TEST(StepControl, ADurationLastsWholeControlPeriodsAtLeastOne) {
  SimConfig sim;  // 1 ms periods
  for (const auto& [duration, ticks] : std::vector<std::pair<double, long>>{
           {14.0, 14000}, {0.0105, 11}, {0.001, 1}, {1e-300, 1}, {0.35, 350}}) {
    sim.duration_s = duration;
    EXPECT_EQ(control_ticks(sim), ticks) << duration;
  }
}

}  // namespace
}  // namespace wormtune
