// What every stage of the fit shares: the channels, the parameters x = (ln C_d, ln v_e, ln s,
// t_ign, b_a, h_0, C_p, v_0) (fit.hpp) and the problem they form with the flight model's data.
#pragma once

#include <fmt/format.h>

#include <array>
#include <bitset>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <utility>

#include "flight_model.hpp"

namespace tvc::tuner::fit_detail {

enum Channel : int { kAltitude = 0, kAxialAccel = 1, kVerticalSpeed = 2, kChannelCount = 3 };
constexpr std::array<const char*, kChannelCount> kChannelNames = {"altitude", "axial_accel",
                                                                  "vertical_speed"};
constexpr std::array<const char*, kChannelCount> kChannelUnits = {"m", "m/s^2", "m/s"};
// Parameter order, as in FitResult::parameters.
enum Param : int {
  kCd = 0,
  kVe = 1,
  kScale = 2,
  kIgnition = 3,
  kAccelOffset = 4,
  kAltitudeOffset = 5,
  kBaroPortCp = 6,
  kStartSpeed = 7,
  kParamCount = 8
};
constexpr std::array<const char*, kParamCount> kParamNames = {"cd",
                                                              "exhaust_velocity_mps",
                                                              "thrust_scale",
                                                              "ignition_time_s",
                                                              "accel_offset_mps2",
                                                              "pad_altitude_m",
                                                              "baro_port_cp",
                                                              "start_speed_mps"};

// A log that starts in flight: the prior width of its start speed is kStartSpeedRel of the
// estimate plus kStartSpeedAbs.
constexpr double kStartSpeedRel = 0.2;
constexpr double kStartSpeedAbs = 1.0;
// Prior width of the accelerometer's offset when the log has too few pad rows to measure it: the
// BNO055's residual offset after its own calibration, 3 mg one sigma (ImuSpec, sensors.hpp).
constexpr double kAccelOffsetPriorNoPad = 3.0e-3 * kG0;

// Three significant figures, for notes.
inline std::string FormatFigure(double x) { return fmt::format("{:.3g}", x); }

// Which parameters a solve fits (the others held at their values), named by Param:
// ParamMask{{kIgnition, true}, {kStartSpeed, in_flight}}.
class ParamMask {
 public:
  ParamMask() = default;
  ParamMask(std::initializer_list<std::pair<Param, bool>> entries) {
    for (const auto& [param, on] : entries) bits_.set(static_cast<std::size_t>(param), on);
  }
  bool operator[](std::size_t param) const { return bits_.test(param); }
  int count() const { return static_cast<int>(bits_.count()); }

 private:
  std::bitset<kParamCount> bits_;
};

struct Problem {
  FitData data;
  std::array<double, kParamCount> x{};
  std::array<double, kParamCount> x0{};  // prior centres
  std::array<double, kParamCount> w{};   // prior widths (log units; seconds for the ignition)
  ParamMask free;
};

inline TranslationalParams<double> ParamsOf(const std::array<double, kParamCount>& x) {
  return {std::exp(x[kCd]), std::exp(x[kVe]), std::exp(x[kScale]), x[kIgnition]};
}

}  // namespace tvc::tuner::fit_detail
