// The controller interface. A controller runs at its own fixed period, independent of
// the body's adaptive step: at each tick it sees the body and what the contacts did over
// the last period, and sets the actuator forces held until the next tick.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wormtune/config.h"
#include "wormtune/contact_state.h"

namespace wormtune {

struct ControlInput {
  double t = 0;                              // time of this tick
  double dt = 0;                             // control period
  std::span<const double> x;                 // node positions, n+1
  std::span<const double> v;                 // node velocities, n+1
  std::span<const double> length;            // segment lengths, n
  std::span<const double> mean_normal_N;     // per-wall N averaged over the last period, n
  std::span<const double> contact_shift_m;   // change of each contact point over the period, n
  std::span<const ContactState> state;       // contact state now, n
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Writes the n actuator forces (positive lengthens the segment) for the coming period.
  virtual void tick(const ControlInput& in, std::span<double> force_N) = 0;
  // Internal signals worth plotting (e.g. SHC activations); empty if none. Their names,
  // one per value, head the columns of controller_trace.csv.
  virtual std::span<const double> trace() const { return {}; }
  virtual std::vector<std::string> trace_names() const { return {}; }
};

// Builds the controller that config.controller.type names.
std::unique_ptr<Controller> make_controller(const Config& config);

}  // namespace wormtune
