// The immutable model: body, pipe, friction and contact rules, validated and built once
// from a Config. Everything a step reads and never writes.
#pragma once

#include "wormtune/config.h"
#include "wormtune/pipe.h"

namespace wormtune {

struct Model {
  explicit Model(const Config& config);

  int n;                      // segments
  double m;                   // node mass
  double l0;                  // link length
  double K;                   // spring scale
  double k_torsion;
  double c_damper;
  double mu_s, mu_k_forward, mu_k_backward;
  bool paper_new_contact_rule;
  double new_contact_slide_speed;
  Pipe pipe;
  SimConfig sim;
  BodyConfig body;
};

}  // namespace wormtune
