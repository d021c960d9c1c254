// The 6-DoF rocket model; see rocket_sim.hpp for the equations and the phases.
#include "tvc/core/rocket_sim.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tvc/core/aero.hpp"
#include "tvc/core/atmosphere.hpp"
#include "tvc/core/force_laws.hpp"
#include "tvc/core/math.hpp"
#include "tvc/core/physics_step.hpp"
#include "tvc/core/rigid_body.hpp"
#include "tvc/core/rk4.hpp"
#include "tvc/core/roll_aero.hpp"

namespace tvc {
namespace {

// Speeds below this are "at rest" for the angle-of-attack and normal-force directions.
constexpr double kTinySpeed = 1e-9;
// s: a kink or the burnout this close to a step end is on it.
constexpr double kKinkTolerance = 1e-9;

}  // namespace

RocketSim::RocketSim(const Vehicle& vehicle, double step_s)
    : veh_(vehicle),
      h_(step_s),
      roll_active_(vehicle.roll_active),
      atm_(vehicle.atmosphere.get()),
      atm_offset_(atm_ != nullptr ? atm_->Offset(vehicle.site_elevation_m) : 0.0) {
  if (!IsValidPhysicsStep(step_s)) {
    throw std::runtime_error("simulation step must divide the 0.01 s control tick");
  }
  q_ = veh_.initial_attitude;
  rail_axis_W_ = q_ * Eigen::Vector3d::UnitZ();
  UpdateConst(last_in_);  // before the first step: gimbal centred, no wind

  // The forcing's kinks (force_laws.hpp): the thrust along the rail against the weight's
  // component there for liftoff.
  kinks_ = ForcingKinks(veh_.curve, 1.0, veh_.mass, veh_.exhaust_velocity, veh_.ignition_time_s,
                        veh_.thrust_dir_motor.z(), GravityAt(0.0) * rail_axis_W_.z());
}

void RocketSim::SetInitialAttitude(const Eigen::Quaterniond& q_WB) {
  q_ = q_WB.normalized();
  if (phase_ == FlightPhase::kPad || phase_ == FlightPhase::kRail) {
    rail_axis_W_ = q_ * Eigen::Vector3d::UnitZ();
  }
}

void RocketSim::SetFreeFlightState(const RigidState& s) {
  p_ = s.p_W;
  v_ = s.v_W;
  q_ = s.q_WB.normalized();
  w_ = s.w_B;
  if (veh_.held_roll_rate_radps) w_.z() = *veh_.held_roll_rate_radps;
  roll_active_ = roll_active_ || w_.z() != 0.0;  // a start spinning is a roll to damp
  phase_ = FlightPhase::kFreeFlight;
  if (ev_.liftoff_time < 0.0) ev_.liftoff_time = t_;
  if (ev_.rail_exit_time < 0.0) {
    ev_.rail_exit_time = t_;
    ev_.rail_exit_speed = v_.norm();
  }
}

RigidState RocketSim::state() const { return {p_, v_, q_, w_}; }

RocketSim::State RocketSim::Pack() const {
  State x;
  x << p_, v_, q_.w(), q_.x(), q_.y(), q_.z(), w_;
  return x;
}

void RocketSim::Unpack(const State& x) {
  p_ = x.segment<3>(0);
  v_ = x.segment<3>(3);
  q_ = Eigen::Quaterniond(x[6], x[7], x[8], x[9]).normalized();
  w_ = x.segment<3>(10);
}

void RocketSim::UpdateConst(const SimInputs& in) {
  const bool same_gimbal = have_c_ && in.gimbal_x_rad == last_in_.gimbal_x_rad &&
                           in.gimbal_y_rad == last_in_.gimbal_y_rad;
  if (!same_gimbal) {
    // Rx(a) Ry(b) written out: [[cb, 0, sb], [sa sb, ca, -sa cb], [-ca sb, sa, ca cb]].
    const double sa = std::sin(in.gimbal_x_rad), ca = std::cos(in.gimbal_x_rad);
    const double sb = std::sin(in.gimbal_y_rad), cb = std::cos(in.gimbal_y_rad);
    Eigen::Matrix3d r_gimbal;
    r_gimbal << cb, 0.0, sb, sa * sb, ca, -sa * cb, -ca * sb, sa, ca * cb;
    c_.d_B = r_gimbal * veh_.thrust_dir_motor;
    c_.r_off_B = r_gimbal * veh_.thrust_offset_motor;
    if (veh_.gimbal_roll_rad != 0.0) {
      // The whole gimbal turned about body z: its x axis at gimbal_roll_rad from body x.
      const Eigen::Matrix3d r_roll =
          Eigen::AngleAxisd(veh_.gimbal_roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      c_.d_B = r_roll * c_.d_B;
      c_.r_off_B = r_roll * c_.r_off_B;
    }
    have_c_ = true;
  }
  c_.wind_W = in.wind_W;
  c_.motor_roll_noise_nm = in.motor_roll_noise_nm;
}

double RocketSim::ChuteCds(double t) const {
  double cds = 0.0;
  const double tau = veh_.inflation_time;
  auto ramp = [tau](double dt) { return tau > 0.0 ? std::clamp(dt / tau, 0.0, 1.0) : 1.0; };
  if (ev_.drogue_time >= 0.0) cds += veh_.drogue_cds * ramp(t - ev_.drogue_time);
  if (ev_.main_time >= 0.0) cds += veh_.main_cds * ramp(t - ev_.main_time);
  return cds;
}

const RocketSim::MotorState& RocketSim::MotorAt(double t, std::size_t& hint) const {
  if (t != motor_.t) {
    const double t_motor = t - veh_.ignition_time_s;
    motor_.t = t;
    const MotorSample<double> m = tvc::MotorAt(veh_.curve, 1.0, t_motor, hint);
    motor_.thrust = m.thrust;
    const double burnt_by = veh_.mass.DepletionImpulse(t_motor, m.impulse, 1.0);
    // After burnout (and before ignition) the impulse stands still, and so do the mass figures.
    if (burnt_by != motor_.impulse || !(motor_.mp.mass > 0.0)) {
      motor_.impulse = burnt_by;
      motor_.mp = veh_.mass.Properties(burnt_by, veh_.exhaust_velocity);
    }
  }
  return motor_;
}

// Written out in scalars, each expression in the order Eigen evaluated the vector form it
// replaces (x^T y as (x0 y0 + x1 y1) + x2 y2, matrix rows likewise), so the numbers are the same
// bit for bit; the vector form spent half its time moving packets.
template <bool kTranslationOnly>
RocketSim::State RocketSim::Derivative(double t, const State& x, const StepConst& c,
                                       std::size_t& hint) const {
  const MotorState& motor = MotorAt(t, hint);
  const double thrust = motor.thrust;
  const MassProperties& mp = motor.mp;

  const double vx = x[3], vy = x[4], vz = x[5];
  // R_WB of q = (w, x, y, z), as Eigen's Quaternion::toRotationMatrix forms it.
  const double qw = x[6], qx = x[7], qy = x[8], qz = x[9];
  const double tx = 2.0 * qx, ty = 2.0 * qy, tz = 2.0 * qz;
  const double twx = tx * qw, twy = ty * qw, twz = tz * qw;
  const double txx = tx * qx, txy = ty * qx, txz = tz * qx;
  const double tyy = ty * qy, tyz = tz * qy, tzz = tz * qz;
  const double r00 = 1.0 - (tyy + tzz), r01 = txy - twz, r02 = txz + twy;
  const double r10 = txy + twz, r11 = 1.0 - (txx + tzz), r12 = tyz - twx;
  const double r20 = txz - twy, r21 = tyz + twx, r22 = 1.0 - (txx + tyy);
  const double ax = vx - c.wind_W.x(), ay = vy - c.wind_W.y(), az = vz - c.wind_W.z();
  const double rho = Density(x[2]);
  const double area = veh_.reference_area;

  State dx;
  dx[0] = vx;
  dx[1] = vy;
  dx[2] = vz;
  for (int i = 6; i < 13; ++i) dx[i] = 0.0;

  if (phase_ == FlightPhase::kUnderChute) {
    const double speed2 = (ax * ax + ay * ay) + az * az;
    const double cds = DragCoefficient(speed2, x[2], thrust, t) * area + ChuteCds(t);
    const double k = 0.5 * rho * std::sqrt(speed2) * cds;
    const double inv_m = 1.0 / mp.mass;
    dx[3] = (thrust * r02 - k * ax) * inv_m + 0.0;
    dx[4] = (thrust * r12 - k * ay) * inv_m + 0.0;
    dx[5] = (thrust * r22 - k * az) * inv_m + -GravityAt(x[2]);
    return dx;
  }

  // v_air_B = R_WB^T v_air_W.
  const double bx = (r00 * ax + r10 * ay) + r20 * az;
  const double by = (r01 * ax + r11 * ay) + r21 * az;
  const double bz = (r02 * ax + r12 * ay) + r22 * az;
  const double speed = std::sqrt((bx * bx + by * by) + bz * bz);
  const double qbar = 0.5 * rho * speed * speed;

  // Forces in body axes.
  const double ftx = thrust * c.d_B.x(), fty = thrust * c.d_B.y(), ftz = thrust * c.d_B.z();
  const double f_axial =
      (bz >= 0.0 ? -1.0 : 1.0) * qbar * DragCoefficient(speed * speed, x[2], thrust, t) * area;
  double fnx = 0.0, fny = 0.0;
  if (speed > kTinySpeed) {
    const double k = -veh_.cn_alpha * qbar * area / speed;
    fnx = k * bx;
    fny = k * by;
  }
  const double fx = ftx + (0.0 + fnx), fy = fty + (0.0 + fny), fz = ftz + (f_axial + 0.0);
  const double g = -GravityAt(x[2]);
  const double inv_m = 1.0 / mp.mass;
  // a_W = R_WB f_B / m + g_W (Eigen summed the third row's products the other way round).
  const double awx = ((r00 * fx + r01 * fy) + r02 * fz) * inv_m + 0.0;
  const double awy = ((r10 * fx + r11 * fy) + r12 * fz) * inv_m + 0.0;
  const double awz = (r20 * fx + (r21 * fy + r22 * fz)) * inv_m + g;

  if (phase_ == FlightPhase::kPad || phase_ == FlightPhase::kRail) {
    // The pad (the rail's lower stop) holds the rocket until the net force points up the rail.
    const Eigen::Vector3d& u = rail_axis_W_;
    const double a_along = RailAcceleration((u.x() * awx + u.y() * awy) + u.z() * awz,
                                            (u.x() * x[0] + u.y() * x[1]) + u.z() * x[2],
                                            (u.x() * vx + u.y() * vy) + u.z() * vz);
    dx[3] = a_along * u.x();
    dx[4] = a_along * u.y();
    dx[5] = a_along * u.z();
    return dx;
  }

  dx[3] = awx;
  dx[4] = awy;
  dx[5] = awz;
  if constexpr (kTranslationOnly) return dx;

  // Free flight: moments about the CG in body axes, (r_pivot + r_off) x f_thrust + r_cp x f_n.
  const double cg = mp.cg_m;
  const double rpx = 0.0 + c.r_off_B.x(), rpy = 0.0 + c.r_off_B.y();
  const double rpz = (cg - veh_.pivot_m) + c.r_off_B.z();
  const double rcz = cg - veh_.cp_m;
  double taux = (rpy * ftz - rpz * fty) + (0.0 * 0.0 - rcz * fny);
  double tauy = (rpz * ftx - rpx * ftz) + (rcz * fnx - 0.0 * 0.0);
  double tauz = (rpx * fty - rpy * ftx) + (0.0 * fny - 0.0 * fnx);
  const double wx = x[10], wy = x[11], wz = x[12];
  if (roll_active_) {
    tauz += RollMoment(rho, speed, bx, by, bz, x[2], wz, thrust, c);
  }
  const double damping = PitchDamping(veh_, rho, speed, cg);
  taux += damping * wx;
  tauy += damping * wy;

  // dq/dt = q (x) (0, w_B) / 2 (rigid_body.hpp's QuaternionRate).
  dx[6] = 0.5 * (-qx * wx - qy * wy - qz * wz);
  dx[7] = 0.5 * (qw * wx + qy * wz - qz * wy);
  dx[8] = 0.5 * (qw * wy + qz * wx - qx * wz);
  dx[9] = 0.5 * (qw * wz + qx * wy - qy * wx);
  // Euler's equations for the axisymmetric body, with one division per distinct moment.
  const double it = mp.inertia_transverse, ia = mp.inertia_axial;
  const double hx = it * wx, hy = it * wy, hz = ia * wz;
  const double inv_t = 1.0 / it;
  dx[10] = (taux - (wy * hz - wz * hy)) * inv_t;
  dx[11] = (tauy - (wz * hx - wx * hz)) * inv_t;
  dx[12] = (tauz - (wx * hy - wy * hx)) * (1.0 / ia);
  if (veh_.held_roll_rate_radps) dx[12] = 0.0;  // whatever the moments, the rate is held
  return dx;
}

double RocketSim::RollMoment(double rho, double speed, double bx, double by, double bz, double z,
                             double wz, double thrust, const StepConst& c) const {
  double m = 0.0;
  if (veh_.average_thrust_n > 0.0) {
    m += (veh_.motor_roll_torque_nm + c.motor_roll_noise_nm) * (thrust / veh_.average_thrust_n);
  }
  if (speed > kTinySpeed && !veh_.roll.sets.empty()) {
    const double beta = RollBeta(speed / SoundSpeed(z));
    const double alpha = std::atan2(std::sqrt(bx * bx + by * by), bz);
    m += RollForcingMoment(veh_.roll, 0.5 * rho * speed * speed, beta, alpha) +
         RollDampingMoment(veh_.roll, rho, speed, beta, wz);
  }
  return m;
}

void RocketSim::Step(const SimInputs& in) {
  UpdateConst(in);
  last_in_ = in;
  const double t0 = t_;
  // The step's end on the same grid as t_ (step count times h): t0 + h can fall an ulp short of
  // a time that the grid hits exactly (344 * 0.01 + 0.01 < 3.45 = 345 * 0.01).
  const double t1 = static_cast<double>(step_count_ + 1) * h_;
  if (phase_ == FlightPhase::kLanded) {
    ++step_count_;
    t_ = static_cast<double>(step_count_) * h_;
    return;
  }
  // Parachutes latch at the start of the step in which their input is first seen.
  if (in.drogue && ev_.drogue_time < 0.0) ev_.drogue_time = t0;
  if (in.main && ev_.main_time < 0.0) ev_.main_time = t0;
  if (phase_ == FlightPhase::kFreeFlight && (ev_.drogue_time >= 0.0 || ev_.main_time >= 0.0)) {
    phase_ = FlightPhase::kUnderChute;
    w_.setZero();
  }

  const StepConst& c = c_;
  const State x0 = Pack();
  std::size_t& hint = hint_;
  // Classical RK4 over [t0, t1], in pieces split at the forcing's kinks inside the step.
  const State x1 = Rk4AcrossKinks(
      [&](double t, const State& x) { return Derivative(t, x, c, hint); }, t0, t1, x0, kinks_,
      next_kink_, kKinkTolerance, Rk4LastStage::kAtPieceEnd, [](State&) {});

  const Eigen::Vector3d p0 = p_;
  const Eigen::Vector3d v0 = v_;
  Unpack(x1);
  ++step_count_;
  t_ = static_cast<double>(step_count_) * h_;  // no drift from repeated addition

  switch (phase_) {
    case FlightPhase::kPad:
      if (rail_axis_W_.dot(v_) > 0.0) {
        phase_ = FlightPhase::kRail;
        ev_.liftoff_time = t0;
      } else {
        p_.setZero();
        v_.setZero();
      }
      [[fallthrough]];
    case FlightPhase::kRail: {
      const double s1 = rail_axis_W_.dot(p_);
      if (phase_ == FlightPhase::kRail && s1 >= veh_.rail_length) {
        const double s0 = rail_axis_W_.dot(p0);
        const double f = s1 > s0 ? (veh_.rail_length - s0) / (s1 - s0) : 1.0;
        ev_.rail_exit_time = t0 + f * h_;
        ev_.rail_exit_speed = (v0 + f * (v_ - v0)).norm();
        phase_ = FlightPhase::kFreeFlight;
        if (veh_.held_roll_rate_radps) w_.z() = *veh_.held_roll_rate_radps;
      }
      break;
    }
    default:
      break;
  }

  // Burnout within (t0, t1], a burnout within kKinkTolerance of a step end counting as on it.
  const double t_burnout = veh_.ignition_time_s + veh_.burn_time;
  if (ev_.burnout_time < 0.0 && t0 < t_burnout - kKinkTolerance &&
      t1 >= t_burnout - kKinkTolerance) {
    const double f = std::clamp((t_burnout - t0) / h_, 0.0, 1.0);
    ev_.burnout_time = t_burnout;
    ev_.burnout_speed = (v0 + f * (v_ - v0)).norm();
  }
  const double speed = v_.norm();
  ev_.max_speed = std::max(ev_.max_speed, speed);
  ev_.max_mach = std::max(ev_.max_mach, mach());
  ev_.max_dynamic_pressure = std::max(ev_.max_dynamic_pressure, dynamic_pressure());

  const bool airborne = phase_ == FlightPhase::kFreeFlight || phase_ == FlightPhase::kUnderChute;
  if (airborne && ev_.apogee_time < 0.0 && v0.z() > 0.0 && v_.z() <= 0.0) {
    // Vertical speed crosses zero: locate it linearly, height by the cubic Hermite through the
    // step's end points and slopes (the error is far below the step's own).
    const double f = v0.z() / (v0.z() - v_.z());
    const double h00 = 2 * f * f * f - 3 * f * f + 1, h10 = f * f * f - 2 * f * f + f;
    const double h01 = -2 * f * f * f + 3 * f * f, h11 = f * f * f - f * f;
    ev_.apogee_time = t0 + f * h_;
    ev_.apogee_m = h00 * p0.z() + h10 * h_ * v0.z() + h01 * p_.z() + h11 * h_ * v_.z();
  }
  if (airborne && p_.z() <= 0.0 && v_.z() < 0.0) {
    const double f = p0.z() > p_.z() ? p0.z() / (p0.z() - p_.z()) : 1.0;
    ev_.landing_time = t0 + f * h_;
    p_ = p0 + f * (p_ - p0);
    v_ = v0 + f * (v_ - v0);
    ev_.landing_speed = v_.norm();
    phase_ = FlightPhase::kLanded;
  }
}

MassProperties RocketSim::mass_properties() const {
  const double t_motor = t_ - veh_.ignition_time_s;
  const double impulse = veh_.curve.Impulse(t_motor, hint_);
  return veh_.mass.Properties(veh_.mass.DepletionImpulse(t_motor, impulse, 1.0),
                              veh_.exhaust_velocity);
}

double RocketSim::mass() const { return mass_properties().mass; }

double RocketSim::thrust() const { return veh_.curve.Thrust(t_ - veh_.ignition_time_s, hint_); }

Eigen::Vector3d RocketSim::specific_force_B() const {
  if (phase_ == FlightPhase::kLanded) return q_.conjugate() * Eigen::Vector3d(0.0, 0.0, kG0);
  const State dx = Derivative<true>(t_, Pack(), c_, hint_);
  const Eigen::Vector3d a_W = dx.segment<3>(3);
  return q_.conjugate() * (a_W - Eigen::Vector3d(0.0, 0.0, -GravityAt(p_.z())));
}

double RocketSim::angle_of_attack() const {
  const Eigen::Vector3d v_air_B = q_.conjugate() * (v_ - last_in_.wind_W);
  const double speed = v_air_B.norm();
  if (speed < kTinySpeed) return 0.0;
  return std::atan2(v_air_B.head<2>().norm(), v_air_B.z());
}

double RocketSim::mach() const { return (v_ - last_in_.wind_W).norm() / SoundSpeed(p_.z()); }

double RocketSim::dynamic_pressure() const {
  const double rho = Density(p_.z());
  return 0.5 * rho * (v_ - last_in_.wind_W).squaredNorm();
}

double RocketSim::tilt() const { return TiltAngle(q_); }

NominalFlight FlyNominal(const Vehicle& vehicle, double step_s, StopAt stop, double main_altitude_m,
                         double max_time_s) {
  RocketSim sim(vehicle, step_s);
  SimInputs in;
  while (sim.time() < max_time_s && sim.phase() != FlightPhase::kLanded) {
    if (sim.events().apogee_time >= 0.0) {
      if (stop == StopAt::kApogee) break;
      in.drogue = true;
      if (sim.p_W().z() < main_altitude_m) in.main = true;
    }
    sim.Step(in);
  }
  return {sim.events(), sim.time()};
}

}  // namespace tvc
