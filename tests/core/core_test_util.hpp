// Shared helpers for the core tests: the default airframe with its motor read from data/, the
// default scenario's disturbances.
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tvc/core/params.hpp"
#include "tvc/core/rasp.hpp"

namespace tvc::test {

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline MotorData LoadDefaultMotor() {
  const std::string path = TVC_DATA_DIR "/motors/AeroTech_I59WN-P.eng";
  return ParseRasp(ReadText(path), path);
}

// tvc::Airframe{} carries the default figures (docs/DESIGN.md, "The default airframe and motor");
// add the motor.
inline Airframe DefaultAirframe() {
  Airframe a;
  a.motor_data = LoadDefaultMotor();
  a.motor.file = "motors/AeroTech_I59WN-P.eng";
  return a;
}

// The sensors of data/scenarios/default.toml: every imperfection on.
inline SensorScenario ClubFieldSensors() {
  SensorScenario s;
  s.imu_noise = true;
  s.imu_bias = true;
  s.imu_quantisation = true;
  s.imu_latency = true;
  s.fusion_tilt_gain = 1.0;
  s.baro_noise = true;
  s.baro_noise_m = 0.25;
  s.baro_rate_hz = 50.0;
  return s;
}

// The club-field disturbances of data/scenarios/default.toml (a default-constructed Scenario is
// calm: every disturbance and sensor imperfection off). The tuner test
// ScenarioFile.DefaultFileIsTheClubFieldTheCoreTestsFly checks these figures against the file.
inline Scenario ClubFieldScenario() {
  Scenario s;
  s.wind.speed_mps = Spread::Uniform(0.0, 5.0);
  s.wind.direction_deg = Spread::Uniform(0.0, 360.0);
  s.wind.reference_height_m = 10.0;
  s.wind.shear_exponent = 0.14;
  s.wind.turbulence = true;
  s.wind.turbulence_scale = Spread::Uniform(0.5, 1.5);
  s.thrust.misalignment_deg = Spread::Normal(0.3);
  s.thrust.offset_m = Spread::Normal(0.0005);
  s.thrust.scale = Spread::Normal(0.03);
  s.thrust.ignition_delay_s = Spread::Uniform(0.0, 0.3);
  s.thrust.burn_time = Spread::Normal(0.03);
  s.thrust.shape_warp = Spread::Normal(0.1);
  s.gimbal.zero_offset_deg = Spread::Normal(0.15);
  s.gimbal.rate_limit = Spread::Uniform(-0.4, 0.2);
  s.gimbal.time_constant = Spread::Uniform(-0.2, 0.6);
  s.gimbal.deadband_deg = Spread::Uniform(0.1, 0.5);
  s.gimbal.backlash_deg = Spread::Uniform(0.0, 0.3);
  s.gimbal.linkage_gain = Spread::Normal(0.03);
  s.gimbal.pivot_m = Spread::Normal(0.005);
  s.imu.mounting_error_deg = Spread::Normal(0.3);
  s.imu.latency_s = Spread::Uniform(0.010, 0.020);
  s.imu.latency_jitter_s = 0.010;
  s.flight_computer.loop_jitter_s = 0.001;
  s.vibration.scale = Spread::Uniform(0.5, 1.5);
  s.vibration.frequency_hz = Spread::Uniform(40.0, 120.0);
  s.vibration.accel_tone_mps2 = 3.0;
  s.vibration.accel_broadband_mps2 = 1.5;
  s.vibration.gyro_tone_dps = 2.0;
  s.vibration.gyro_broadband_dps = 0.5;
  s.rail.tilt_deg = Spread::Uniform(0.0, 3.0);
  s.rail.tilt_direction_deg = Spread::Uniform(0.0, 360.0);
  s.airframe.mass = Spread::Normal(0.02);
  s.airframe.inertia = Spread::Normal(0.05);
  s.airframe.cd = Spread::Normal(0.05);
  s.airframe.cg_m = Spread::Normal(0.01);
  s.sensors = ClubFieldSensors();
  return s;
}

}  // namespace tvc::test
