#include "wormtune/controller.h"

#include <stdexcept>

#include "wormtune/gait_follower.h"
#include "wormtune/playback_controller.h"
#include "wormtune/shc_controller.h"
#include "wormtune/sine_controller.h"

namespace wormtune {

std::unique_ptr<Controller> make_controller(const Config& config) {
  const ControllerConfig& c = config.controller;
  if (c.type == "sine") return std::make_unique<SineController>(c.sine, config.body.segments);
  if (c.type == "shc") return std::make_unique<ShcController>(config, NoiseFeedback::none);
  if (c.type == "shc_feedback") return std::make_unique<ShcController>(config, NoiseFeedback::normal_force);
  if (c.type == "playback") return std::make_unique<PlaybackController>(c.playback.period_s, c.playback.forces);
  if (c.type == "gait_follower") return std::make_unique<GaitFollower>(config);
  throw std::invalid_argument("controller.type '" + c.type +
                              "' is not one of sine, shc, shc_feedback, playback, gait_follower");
}

}  // namespace wormtune
