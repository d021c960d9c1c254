// DefaultConfig(): the generated header's values, narrowed to the firmware's float.
#include "tvc/fw/config.hpp"

#include <iterator>

#include "tvc/fw/config_table.hpp"
#include "tvc/fw/log_format.hpp"
#include "tvc/fw/units.hpp"
#include "tvc_gains.h"

namespace tvc::fw {
namespace header_fallback {

// The value of an optional figure a header leaves out; a required one has none, and reading it
// from a header that lacks it fails to compile.
template <bool kOptional>
struct Fallback {
  double value;
};
#define TVC_FW_FALLBACK(member, name, label, unit, scale, lo, hi, what, optional, fallback, \
                        tuning)                                                             \
  inline constexpr Fallback<(optional)> name{fallback};
TVC_FW_HEADER_FIGURES(TVC_FW_FALLBACK)
#undef TVC_FW_FALLBACK

}  // namespace header_fallback
}  // namespace tvc::fw

// Qualified lookup takes a constant the header declares; only a constant it lacks is found
// through the using-directive, i.e. the fallback.
namespace tvc::gains {
using namespace ::tvc::fw::header_fallback;
}  // namespace tvc::gains

namespace tvc::fw {
namespace {

constexpr float F(double v) { return static_cast<float>(v); }
constexpr double Figure(double v) { return v; }
template <bool kOptional>
constexpr double Figure(header_fallback::Fallback<kOptional> f) {
  static_assert(kOptional, "tvc_gains.h lacks a figure the flight software needs");
  return f.value;
}

}  // namespace

void SetProvenance(Config& config, const char* text) {
  size_t i = 0;
  for (; text != nullptr && text[i] != '\0' && i + 1 < sizeof(config.provenance); ++i)
    config.provenance[i] = text[i];
  config.provenance[i] = '\0';
}

void SetHeaderHash(Config& config, const char* text) {
  size_t i = 0;
  for (; text != nullptr && text[i] != '\0' && i + 1 < sizeof(config.header_hash); ++i)
    config.header_hash[i] = text[i];
  config.header_hash[i] = '\0';
}

Config DefaultConfig() {
  namespace g = tvc::gains;
  Config c;
  c.control_enabled = true;
  c.use_gyro_attitude = true;

  // Every figure of the table from the header (config_table.hpp); an optional figure the header
  // leaves out takes its fallback (header_fallback above).
#define TVC_FW_READ_FIGURE(member, name, label, unit, scale, lo, hi, what, optional, fallback, \
                           tuning)                                                             \
  c.member = F(Figure(g::name) * (scale));
  TVC_FW_HEADER_FIGURES(TVC_FW_READ_FIGURE)
#undef TVC_FW_READ_FIGURE
#define TVC_FW_READ_CURVE(time_member, value_member, count_member, capacity, time_name, \
                          value_name)                                                   \
  static_assert(std::size(g::time_name) == std::size(g::value_name),                    \
                "tvc_gains.h: " #time_name " and " #value_name " differ in length");    \
  static_assert(std::size(g::time_name) <= static_cast<std::size_t>(capacity),          \
                "tvc_gains.h: " #time_name " has more points than Config holds");       \
  for (std::size_t i = 0; i < std::size(g::time_name); ++i) {                           \
    c.time_member[i] = F(g::time_name[i]);                                              \
    c.value_member[i] = F(g::value_name[i]);                                            \
  }                                                                                     \
  c.count_member = static_cast<uint32_t>(std::size(g::time_name));
  TVC_FW_HEADER_CURVES(TVC_FW_READ_CURVE)
#undef TVC_FW_READ_CURVE
  c.thrust_floor_n = 20.0f;  // a little under the burnout threshold
  c.moment_arm_floor_m = 0.05f;
  // The BNO055 accelerometer's 4 g, less and plus 0.1 m/s^2: 8x its 0.012 m/s^2 rms noise,
  // 10 LSB. A reading clipped at the range sits within one LSB of it (noise and bias are added
  // before the clip), and an unclipped reading this close differs from the truth by under 0.3 %.
  c.accel_clip_mps2 = F(4.0 * units::kG0 - 0.1);
  c.accel_clip_max_mps2 = F(4.0 * units::kG0 + 0.1);

  c.altitude_cutoff_hz = 2.0f;  // group delay about 0.1 s; 0.25 m baro noise -> under 0.1 m
  c.baro_timeout_s = 0.5f;
  c.pad_average_count = 100;
  c.gyro_bias_samples = 200;  // 2 s at 100 Hz

  c.launch_accel_mps2 = 2.0f;  // the design document's threshold ...
  c.launch_hold_s = 0.1f;      // ... held, so handling the rocket on the rail does not launch it
  c.burnout_thrust_n = F(5.0 * units::kPoundForce);  // 5 lbf
  c.burnout_hold_s = 0.05f;
  c.max_burn_s = 12.0f;  // the I59WN-P burns 8.6 s
  // Burnout by low thrust only after 80 % of the nominal burn (a sustain dip or an estimator
  // glitch early in the burn must not centre the gimbal with the motor still pushing), except
  // when the thrust has been under a quarter of the burnout threshold for half a second: the
  // motor has failed (a CATO or a blown nozzle) and there is nothing to steer with. A burning
  // motor never reads that low; the drag error of a coasting rocket stays well under it.
  c.burnout_min_fraction = 0.8f;
  c.cato_thrust_n = 0.25f * c.burnout_thrust_n;
  c.cato_hold_s = 0.5f;
  // Apogee when the fused vertical speed has been below zero for 0.1 s: 1 m/s of speed, 1 m
  // of height below the top; the drogue window is -1.5 .. +2 s around the true apogee, i.e. the
  // speed estimate may err by up to 15 m/s early and 20 m/s late.
  c.apogee_hold_s = 0.1f;
  c.descent_under_power_mps = 5.0f;  // far beyond the filter's speed error under thrust
  c.apogee_backup_s = 25.0f;         // nominal apogee about 17 s after launch
  // Vertical filter. With the IMU: the accelerometer's errors in a_W,z (the clipped boost taken
  // from the nominal curve, a few percent of 60 m/s^2; attitude and bias errors) about 2 m/s^2.
  // Coasting without it: the drag model's error, a few m/s^2 just after burnout, 0 at apogee.
  // Burning without it: the thrust is unknown, up to 7 g. Under a parachute: swinging.
  c.vertical_accel_sigma_mps2 = 2.0f;
  c.vertical_coast_sigma_mps2 = 3.0f;
  c.vertical_burn_sigma_mps2 = 40.0f;
  c.vertical_descent_sigma_mps2 = 1.0f;
  c.baro_sigma_floor_m = 0.1f;
  c.baro_gate_sigma = 5.0f;
  c.baro_reject_count = 10;  // 0.2 s at 50 Hz
  c.baro_stuck_count = 10;
  c.imu_freeze_count = 5;  // six axes identical five times running: never with the BNO055's noise
  c.gyro_range_radps = F(2000.0 * units::kPi / 180.0 * 0.99);
  c.imu_loss_s = 0.1f;
  // 5 m: 20x the barometer's noise before the 2 Hz filter; the default rocket climbs it in 0.9 s,
  // a rocket of thrust-to-weight 1.5 in 1.4 s, so 3 s never undoes a real launch.
  c.launch_confirm_agl_m = 5.0f;
  c.launch_confirm_s = 3.0f;
  c.main_delay_s = 2.0f;  // as AltOS does when apogee is below the main altitude
  c.ground_altitude_m = F(2.0 * units::kFoot);
  c.ground_hold_s = 0.5f;
  c.still_accel_mps2 = 0.5f;
  c.still_rate_radps = 0.1f;
  c.still_altitude_m = 1.0f;  // the main descends about 5 m/s: 10 m over the hold
  c.still_hold_s = 2.0f;
  c.pyro_on_s = 1.0f;
  char text[kProvenanceCapacity];
  TextBuffer b(text, sizeof(text) - 1);
  b.Append("tool=");
  b.Append(g::kProvenanceTool);
  b.Append("; revision=");
  b.Append(g::kProvenanceRevision);
  b.Append("; airframe=");
  b.Append(g::kProvenanceAirframeHash);
  b.Append("; scenario=");
  b.Append(g::kProvenanceScenarioHash);
  b.Append("; objective=");
  b.Append(g::kProvenanceObjective);
  text[b.size()] = '\0';
  SetProvenance(c, text);
  // The tag's bytes are defined in another file (gains_tag.cpp), so the image keeps them whole.
  SetHeaderHash(c, kGainsHeaderTag + kGainsHeaderTagPrefix);
  return c;
}

}  // namespace tvc::fw
