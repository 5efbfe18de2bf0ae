// The physical parameters of contact (Eq. 3) and puncture (Eqs. 4-6): one
// struct each, one JSON reader each and one validator each. A scene file's
// /objects/vase/contact and /objects/hoop/puncture and a protocol's
// /physics/rigid_contact and /physics/puncture are the same sections, read
// by the same functions into the same structs; applying a protocol to a
// scene assigns them. SI inside; common::JsonObject::quantity() accepts the
// seed's units where the key names them (stiffness_N_per_mm, hole_radius_mm,
// alpha_N_per_mm_pow_beta) and the protocol's older names of three puncture
// fields (pop_drop_N, pop_duration_s, shaft_normal_force_N).
#pragma once

#include <string>

#include "common/json_reader.hpp"
#include "common/result.hpp"

namespace heritage::engine {

// Eq. (3) parameters of the vase's penalty/proxy contact.
struct ContactParams {
  double stiffness_N_per_m = 800.0;   // k_c; the seed's 0.8 N/mm
  double damping_Ns_per_m = 1.0;      // b_c, on the penetration rate (passive for k T / 2 < b)
  double friction_coefficient = 0.0;  // Coulomb mu against the turning surface; 0 = frictionless
  double friction_velocity_m_per_s = 0.005;  // [m/s] below this slip speed friction is viscous (no chatter)
  double ramp_time_s = 0.5;           // [s] force ramp when the tool starts inside the vase
};

// Eqs. (4)-(6): the three-phase needle puncture of the fabric.
struct PunctureParams {
  double alpha_N_per_m_pow_beta = 7303.0;  // alpha of Eq. (4), F1 = alpha x^beta with x in metres
  double beta = 1.5;                       // Eq. (4) exponent (the seed: ~1.5)
  double yield_force_N = 1.2;              // F_yield; Gurarda & Meric 2005: 1.0-1.4 N peak (FACTS.md)
  double drop_force_N = 0.9;               // Delta F of Eq. (5): the pop (protocols: pop_drop_N)
  double drop_time_s = 0.005;              // [s] the pop is shaped over this time (impulse limit; protocols: pop_duration_s)
  double friction_coefficient = 0.3;       // mu of Eq. (6)
  double grip_normal_force_N = 1.0;        // F_normal of Eq. (6): the weave's grip on the shaft (protocols: shaft_normal_force_N)
  double grip_stiffness_N_per_m = 2000.0;  // axial stiffness of the stick-slip friction proxy
  double lateral_stiffness_N_per_m = 300.0;  // the hole holds the shaft laterally
  double lateral_damping_Ns_per_m = 0.5;
  double lateral_max_force_N = 1.5;        // the weave gives way beyond this
  double hole_radius_m = 0.0005;           // re-entry within this radius of a hole needs no yield
  double exit_hysteresis_m = 0.0002;       // the tip must rise this far above the fabric to exit
  int max_holes = 256;                     // fixed capacity of the hole list (overflow counted)
};

// Read the keys the object holds into the struct (absent keys keep its
// values) and refuse unknown keys. Numbers must be finite; ranges are the
// validators' business.
common::Status read_contact(common::JsonObject& object, ContactParams& contact);
common::Status read_puncture(common::JsonObject& object, PunctureParams& puncture);

// Ranges and relations. `pointer` is the section's JSON pointer in `file`;
// `aliases` (may be null) maps an SI key's pointer to the one the file used.
common::Status validate_contact(const ContactParams& contact, const std::string& file, const std::string& pointer,
                                const common::KeyAliases* aliases);
common::Status validate_puncture(const PunctureParams& puncture, const std::string& file, const std::string& pointer,
                                 const common::KeyAliases* aliases);

}  // namespace heritage::engine
