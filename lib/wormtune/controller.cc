#include "wormtune/controller.h"

#include <stdexcept>

#include "wormtune/sine_controller.h"

namespace wormtune {

std::unique_ptr<Controller> make_controller(const Config& config) {
  const ControllerConfig& c = config.controller;
  if (c.type == "sine") return std::make_unique<SineController>(c.sine, config.body.segments);
  throw std::invalid_argument("controller.type '" + c.type + "' is not implemented yet");
}

}  // namespace wormtune
