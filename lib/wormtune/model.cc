#include "wormtune/model.h"

namespace wormtune {

Model::Model(const Config& config)
    : n(config.body.segments),
      m(config.body.node_mass_kg),
      l0(config.body.link_length_m),
      K(config.body.spring_K_N),
      k_torsion(config.body.torsion_k_Nm_per_rad),
      c_damper(config.body.damping_Ns_per_m),
      mu_s(config.friction.mu_static),
      mu_k_forward(config.friction.mu_kinetic),
      mu_k_backward(config.friction.mu_kinetic_backward < 0 ? config.friction.mu_kinetic
                                                            : config.friction.mu_kinetic_backward),
      paper_new_contact_rule(config.contact.new_contact_rule == "paper"),
      new_contact_slide_speed(config.contact.new_contact_slide_speed_mps),
      pipe(config.pipe),
      sim(config.sim),
      body(config.body) {}

}  // namespace wormtune
