// Test helpers for the flight software: a vertical (1-D) flight that feeds a FlightComputer the
// samples a perfect BNO055 and barometer would give, and closes the loop on the pyro outputs
// (drogue and main drag). It is not the 6-DoF simulator: it exists so that the state machine and
// the estimator can be checked against a known truth (apogee time, altitudes, thrust, mass)
// without the core library, with faults injected on purpose.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tvc/fw/config.hpp"
#include "tvc/fw/flight_computer.hpp"
#include "tvc/fw/hal.hpp"
#include "tvc/fw/units.hpp"

namespace tvc::fw::test {

// A sink that keeps everything written, and counts flushes.
class StringSink : public LogSink {
 public:
  void Write(const char* data, size_t n) override { text.append(data, n); }
  void Flush() override { ++flushes; }
  std::string text;
  int flushes = 0;
};

// xorshift64*: the tests' own deterministic noise (no std:: distributions).
class TestRng {
 public:
  explicit TestRng(uint64_t seed) : s_(seed ? seed : 1u) {}
  double Uniform() {  // [0, 1)
    s_ ^= s_ >> 12;
    s_ ^= s_ << 25;
    s_ ^= s_ >> 27;
    return static_cast<double>((s_ * 2685821657736338717ull) >> 11) * 0x1.0p-53;
  }
  double Normal() {  // Box-Muller
    const double u1 = 1.0 - Uniform();
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  uint64_t s_;
};

inline ImuSample StillImu(double f_z = units::kG0) {
  ImuSample s{};
  s.accel_mps2[2] = static_cast<float>(f_z);
  s.lin_accel_mps2[2] = static_cast<float>(f_z - units::kG0);
  s.quat_wxyz[0] = 1.0f;
  s.valid = true;
  return s;
}

struct Faults {
  double baro_noise_m = 0.0;
  double baro_spike_probability = 0.0;   // per reading
  double baro_spike_m = 0.0;             // +- this
  double imu_dropout_probability = 0.0;  // per tick: valid = false with garbage values
  double nan_probability = 0.0;          // per tick: NaN in one IMU field and the baro reading
  double accel_noise_mps2 = 0.0;
  bool baro_dead = false;    // every reading invalid and NaN
  int baro_every_ticks = 2;  // a fresh reading every this many ticks (50 Hz)
  double imu_freeze_from_s = -1.0, imu_freeze_to_s = -1.0;  // the IMU repeats one sample
  uint64_t seed = 1;
};

struct Event {
  FlightState state;
  double t_s;
  double altitude_m;  // true altitude above the pad
};

// A vertical flight: rail-free, the body stays vertical, thrust from a simple curve.
struct VerticalFlight {
  // Vehicle (the default airframe's figures) and the motor curve: ramp, boost, sustain, tail-off.
  double rocket_kg = 1.9, casing_kg = 0.215, propellant_kg = 0.272;
  double ve_mps = 1789.36;
  double cd = 0.45, area_m2 = 0.00456036731187748;
  double drogue_cds_m2 = 0.3, main_cds_m2 = 1.5;
  double rho = 1.225;
  double g = units::kG0;
  double pad_asl_m = 100.0;
  double ignition_s = 2.0;  // on the pad before ignition
  double boost_n = 150.0, boost_end_s = 1.5, sustain_n = 40.0, burn_end_s = 7.5, tail_s = 0.3;
  double thrust_scale = 1.0;

  double Thrust(double t_since_ignition) const {
    const double t = t_since_ignition;
    double f = 0.0;
    if (t < 0.0)
      f = 0.0;
    else if (t < 0.05)
      f = boost_n * t / 0.05;
    else if (t < boost_end_s)
      f = boost_n;
    else if (t < boost_end_s + 0.2)
      f = boost_n + (sustain_n - boost_n) * (t - boost_end_s) / 0.2;
    else if (t < burn_end_s)
      f = sustain_n;
    else if (t < burn_end_s + tail_s)
      f = sustain_n * (1.0 - (t - burn_end_s) / tail_s);
    return f * thrust_scale;
  }
};

struct FlightResult {
  std::vector<Event> events;
  bool drogue_fired = false, main_fired = false;
  double drogue_first_s = -1, main_first_s = -1;
  double apogee_s = 0, apogee_m = 0;
  double drogue_altitude_m = 0, main_altitude_m = 0;
  double max_thrust_error_n = 0;   // |T_est - T_true| over the burn after 0.2 s, away from steps
  double final_mass_error_kg = 0;  // at burnout
  double max_speed_mps = 0;
  int ticks = 0;
  bool finite_outputs = true;
  double max_gimbal_rad = 0;
};

// Flies the vertical flight through fc (100 Hz ticks, 10 integration substeps per tick) until
// GROUND plus a few seconds, or t_end_s.
inline FlightResult Fly(FlightComputer& fc, const VerticalFlight& v, const Faults& faults,
                        LogSink* log = nullptr, double t_end_s = 200.0) {
  FlightResult r;
  TestRng rng(faults.seed);
  const double dt = 0.01;
  const int sub = 10;
  double h = 0.0, vel = 0.0, t = 0.0, prop = v.propellant_kg;
  bool drogue_open = false, main_open = false;
  ImuSample frozen{};
  bool frozen_held = false;
  FlightState last = fc.state();
  double ground_since = -1.0;
  for (int k = 0; t < t_end_s; ++k) {
    // Integrate the truth over the tick (semi-implicit Euler, small steps).
    double f_z = v.g;  // specific force, body z up
    double thrust = 0.0;
    for (int i = 0; i < sub; ++i) {
      const double hs = dt / sub;
      thrust = v.Thrust(t - v.ignition_s);
      const double m = v.rocket_kg + v.casing_kg + prop;
      double cds = v.cd * v.area_m2;
      if (drogue_open) cds += v.drogue_cds_m2;
      if (main_open) cds += v.main_cds_m2;
      const double drag = 0.5 * v.rho * vel * std::fabs(vel) * cds;  // opposes motion
      double a = (thrust - drag) / m - v.g;
      if (h <= 0.0 && a < 0.0 && vel <= 0.0) {  // resting on the pad or the ground
        a = 0.0;
        vel = 0.0;
        h = 0.0;
      }
      f_z = a + v.g;
      vel += a * hs;
      h += vel * hs;
      if (h < 0.0) {
        h = 0.0;
        vel = 0.0;
      }
      prop -= thrust / v.ve_mps * hs;
      if (prop < 0.0) prop = 0.0;
      t += hs;
    }
    if (h > r.apogee_m) {
      r.apogee_m = h;
      r.apogee_s = t;
    }
    if (std::fabs(vel) > r.max_speed_mps) r.max_speed_mps = std::fabs(vel);

    Inputs in{};
    in.time_us = static_cast<uint32_t>(std::lround(t * 1e6));
    in.imu = StillImu(f_z + faults.accel_noise_mps2 * rng.Normal());
    if (rng.Uniform() < faults.imu_dropout_probability) {
      in.imu.valid = false;
      in.imu.accel_mps2[2] = 1e6f;
      in.imu.lin_accel_mps2[2] = 1e6f;
    }
    in.baro.valid = true;
    in.baro.fresh = (k % faults.baro_every_ticks) == 0;
    double baro = v.pad_asl_m + h + faults.baro_noise_m * rng.Normal();
    if (rng.Uniform() < faults.baro_spike_probability)
      baro += (rng.Uniform() < 0.5 ? -1.0 : 1.0) * faults.baro_spike_m;
    in.baro.altitude_m = static_cast<float>(baro);
    if (rng.Uniform() < faults.nan_probability) {
      in.imu.accel_mps2[static_cast<int>(rng.Uniform() * 3.0)] = NAN;
      in.imu.quat_wxyz[0] = NAN;
      in.baro.altitude_m = NAN;
    }

    if (faults.baro_dead) in.baro = {NAN, true, false};
    if (t >= faults.imu_freeze_from_s && t < faults.imu_freeze_to_s) {
      if (!frozen_held) frozen = in.imu;
      frozen_held = true;
      in.imu = frozen;
    }
    const Outputs out = fc.Update(in, log);
    ++r.ticks;
    if (!std::isfinite(out.gimbal_x_rad) || !std::isfinite(out.gimbal_y_rad))
      r.finite_outputs = false;
    r.max_gimbal_rad = std::fmax(r.max_gimbal_rad, std::fabs(out.gimbal_x_rad));
    r.max_gimbal_rad = std::fmax(r.max_gimbal_rad, std::fabs(out.gimbal_y_rad));
    if (out.state != last) {
      r.events.push_back({out.state, t, h});
      if (out.state == FlightState::kCruise) {
        const double burnt = v.propellant_kg - prop;
        const double m_true = v.rocket_kg + v.casing_kg + v.propellant_kg - burnt;
        r.final_mass_error_kg = fc.estimator().mass_kg() - m_true;
      }
      last = out.state;
    }
    const double t_burn = t - v.ignition_s;
    const bool steady = t_burn > 0.2 && std::fabs(t_burn - v.boost_end_s) > 0.35 &&
                        t_burn < v.burn_end_s - 0.1 && out.state == FlightState::kAscent;
    if (steady && faults.accel_noise_mps2 == 0.0)
      r.max_thrust_error_n =
          std::fmax(r.max_thrust_error_n, std::fabs(fc.estimator().thrust_n() - thrust));
    if (out.pyro_drogue && !r.drogue_fired) {
      r.drogue_fired = true;
      r.drogue_first_s = t;
      r.drogue_altitude_m = h;
    }
    if (out.pyro_main && !r.main_fired) {
      r.main_fired = true;
      r.main_first_s = t;
      r.main_altitude_m = h;
    }
    drogue_open = drogue_open || out.pyro_drogue;
    main_open = main_open || out.pyro_main;
    if (out.state == FlightState::kGround) {
      if (ground_since < 0.0) ground_since = t;
      if (t - ground_since > 3.0) break;
    }
  }
  return r;
}

}  // namespace tvc::fw::test
