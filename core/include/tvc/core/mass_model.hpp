// Mass, centre of mass and inertia of the rocket as its propellant burns.
//
// Propellant burnt = (thrust impulse so far) / v_e, clamped at the loaded propellant mass: the
// mass flow is mdot = T / v_e, integrated in closed form through the thrust curve's running
// impulse, so mass needs no state of its own. Three parts, each at its own station (measured from
// the nose tip, positive aft), combined with the parallel-axis theorem:
//   rocket without motor: mass, CG and inertia given;
//   casing (dry motor): thin tube, radius r_c, motor length L:
//       I_axial = m r_c^2,  I_transverse = m (r_c^2 / 2 + L^2 / 12);
//   propellant: solid cylinder of radius d/2 and the motor's length (its density falls as it
//       burns, a simplification that keeps its CG at the motor's CG):
//       I_axial = m r_p^2 / 2,  I_transverse = m (3 r_p^2 + L^2) / 12.
// The mass and the propellant mass are templated for automatic differentiation.
#pragma once

namespace tvc {

struct MassProperties {
  double mass;                // kg
  double cg_m;                // station, m from the nose tip
  double inertia_transverse;  // about the CG, kg m^2
  double inertia_axial;       // kg m^2
};

struct MassModel {
  double rocket_mass = 0.0;  // without motor
  double rocket_cg_m = 0.0;
  double rocket_inertia_transverse = 0.0;  // about the rocket's own CG
  double rocket_inertia_axial = 0.0;
  double casing_mass = 0.0;
  double propellant_mass = 0.0;  // loaded
  double motor_cg_m = 0.0;       // station of the casing's and the propellant's CG
  double motor_length = 0.0;
  double casing_radius = 0.0;
  double propellant_radius = 0.0;

  // A constant mass flow (a liquid engine's tanks): the propellant burnt grows linearly over the
  // burn, not with the impulse. Held as the impulse that burns the same mass (so every caller
  // keeps the impulse argument): flow_impulse N s (the curve's whole) spread evenly over
  // flow_time s (its burn); 0: burnt with the impulse, the law of solid motors.
  double flow_time = 0.0;
  double flow_impulse = 0.0;
  // The impulse that sets the mass `t_motor` s after ignition, the curve's running impulse being
  // `impulse` at thrust scale `scale`.
  template <class T>
  T DepletionImpulse(const T& t_motor, const T& impulse, const T& scale) const {
    if (!(flow_time > 0.0)) return impulse;
    if (!(t_motor > 0.0)) return T(0.0);
    if (t_motor >= flow_time) return scale * flow_impulse;
    return scale * flow_impulse * (t_motor / flow_time);
  }

  // Propellant left after `impulse` N s of thrust at exhaust velocity v_e.
  template <class T>
  T PropellantLeft(const T& impulse, const T& v_e) const {
    const T burnt = impulse / v_e;
    if (burnt >= propellant_mass) return T(0.0);
    return propellant_mass - burnt;
  }
  template <class T>
  T Mass(const T& impulse, const T& v_e) const {
    return rocket_mass + casing_mass + PropellantLeft(impulse, v_e);
  }

  MassProperties Properties(double impulse, double v_e) const {
    const double mp = PropellantLeft(impulse, v_e);
    const double m_motor = casing_mass + mp;
    const double m = rocket_mass + m_motor;
    const double cg = (rocket_mass * rocket_cg_m + m_motor * motor_cg_m) / m;
    const double dr = rocket_cg_m - cg;
    const double dm = motor_cg_m - cg;
    const double l2 = motor_length * motor_length;
    const double rc2 = casing_radius * casing_radius;
    const double rp2 = propellant_radius * propellant_radius;
    const double it = rocket_inertia_transverse + rocket_mass * dr * dr +
                      casing_mass * (0.5 * rc2 + l2 / 12.0) + mp * (3.0 * rp2 + l2) / 12.0 +
                      m_motor * dm * dm;
    const double ia = rocket_inertia_axial + casing_mass * rc2 + 0.5 * mp * rp2;
    return {m, cg, it, ia};
  }
};

}  // namespace tvc
