// Initial guesses of a gait problem besides its own kinematic profile
// (GaitProblem::initial_guess): solved from several, a job shows whether its optimum
// depends on the start.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "optim/gait/gait_problem.h"
#include "wormtune/config.h"
#include "wormtune/run.h"

namespace wormtune {

// The kinematic profile perturbed, deterministically by `seed`: each free length control by
// up to a quarter of its range either way (the nodes re-stacked from the tail), every
// actuator force by up to 10 N, and a free period by up to 20%.
std::vector<double> perturbed_start(const GaitProblem& p, std::uint64_t seed);

// A steady cycle of controller A (eq. 6's sine at the problem's frequency, one wave per
// schedule wave) simulated in the straight pipe of `config` (the job's body, friction and
// contact rules): the node positions at the knots, its forces at the collocation points and
// the stride of its last full period, its phase shifted to agree best with the schedule's
// contacts. A's anchors slip and do not follow the schedule: the start is infeasible, but
// it is the body's own motion. A failed run, or one short of its last two periods, gives
// no start: `failure` says why ("start_failed: ..."). The cycle is simulated by `simulate`
// (empty: wormtune::simulate; the gait job's goes through the shared runner).
struct SimulatedStart {
  std::vector<double> z;
  std::string failure;  // "" if z is a start
};
SimulatedStart simulated_start(const GaitProblem& p, Config config,
                               const std::function<Run(const Config&)>& simulate = {});

}  // namespace wormtune
