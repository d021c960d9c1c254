// Ascent estimator: the design document's eq. 3.1-3.8 with their fixes (docs/DESIGN.md, "Equations
// 3.1-3.12").
//
//   a_W = q_WB (x) f_B (x) q_WB* + (0, 0, -g)         inertial acceleration (3.1; f_B is the
//                                                     accelerometer's specific force)
//   v_W += a_W dt                                     Euler integration (3.2)
//   v_B = q_WB* (x) v_W (x) q_WB                      body-frame velocity (3.3)
//   D = 1/2 rho(h) |v|^2 Cd r(M) A                    drag, ISA troposphere density (3.4);
//                                                     r(M) the optional C_d(Mach) curve
//   T = max(0, m f_z,B + D)                           thrust from Newton's law (3.5, fixed)
//   m_p -= T / v_e dt                                 propellant burnt (3.6)
//   m, x_cg, I' about the moving CG (parallel axis)   mass properties (3.7)
//   l = x_pivot - x_cg                                moment arm of the gimbal (3.8)
// The estimator knows no wind, so "air speed" is the ground speed; the vehicle figures come from
// the Config. The conversion K = I'/(T l) is bounded in the controller.
//
// Accelerometer clipping. The BNO055 reads at most 4 g, and a motor like the I59WN-P pushes
// about 7 g for its first 1.6 s: a clipped f_z would cap T near 94 N, under-integrate the
// velocity (and so the drag, and every later thrust estimate). While the axial reading is at the
// clip (within Config::accel_clip_mps2 .. accel_clip_max_mps2) and the motor is burning, the
// axial specific force is
// predicted from the motor's nominal thrust curve at the time since ignition instead,
//   f_z = max(f_z,read, (T_nom(t) - D) / m),
// (the clipped reading is a lower bound of the true one), and velocity, thrust and mass follow
// from it as above. Time since ignition = time since launch detection + the time the nominal
// curve takes to lift the loaded rocket at launch_accel over g (LaunchDetectDelay).
// Unpowered (the state machine past burnout, or on the pad) the thrust is reported as 0 and no
// propellant burns: the estimate T = m f_z + D is only meaningful under power (under a
// parachute the drag term would read tens of newtons). Speed is bounded (kMaxSpeed_mps) so the
// outputs stay finite whatever the inputs.
#pragma once

#include <cstdint>

#include "tvc/fw/config.hpp"
#include "tvc/fw/math.hpp"

namespace tvc::fw {

// The Config's nominal thrust at time t since ignition (0 outside the curve or with no curve);
// `hint` is the segment of the previous call (start at 0): time moves forward, so the lookup
// costs O(1) amortised.
float NominalThrust(const Config& config, float t_s, uint32_t& hint);
// The nominal burn time (the curve's last time), 0 with no curve.
float NominalBurnTime(const Config& config);
// Time from ignition until the nominal thrust first exceeds m0 (g + launch_accel), the loaded
// rocket's weight plus the launch detector's threshold: the lag of the detected launch behind
// ignition (the detector's hold is part of the time since launch already). 0 with no curve.
float LaunchDetectDelay(const Config& config);

class Estimator {
 public:
  explicit Estimator(const Config& config);

  // At rest on the pad: zero velocity, full propellant.
  void Reset();
  // The speed the velocity estimate is held under: Mach 3, far past any model rocket on a
  // 38 mm motor; it keeps drag and thrust finite when the inputs are garbage.
  static constexpr float kMaxSpeed_mps = 1000.0f;

  // One step of dt seconds with attitude q_WB, specific force f_B and the altitude above sea
  // level (for the air density). `powered`: the motor may be burning (launch run-up and ASCENT);
  // `time_since_launch_s`: from the launch detection (negative or NaN: unknown, then a clipped
  // reading is used as it is). Non-finite q_WB, f_B or dt leave the state unchanged.
  void Update(const Quat& q_WB, const Vec3& f_B, float altitude_asl_m, float dt_s,
              bool powered = true, float time_since_launch_s = -1.0f);

  // ISA troposphere density [kg/m^3] at geopotential altitude h (clamped to -500 m .. 11 km).
  static float AirDensity(float altitude_asl_m);
  // ISA troposphere speed of sound, sqrt(gamma R T) with T = T0 - L h (h clamped as above).
  static float SpeedOfSound(float altitude_asl_m);
  // The config's C_d multiplier at `mach` (1 without a curve).
  static float DragRatio(const Config& c, float mach);

  const Vec3& a_W() const { return a_W_; }
  const Vec3& v_W() const { return v_W_; }
  const Vec3& v_B() const { return v_B_; }
  float drag_n() const { return drag_n_; }
  float thrust_n() const { return thrust_n_; }
  float propellant_kg() const { return propellant_kg_; }
  float mass_kg() const { return mass_kg_; }
  float cg_m() const { return cg_m_; }
  float inertia_transverse_kgm2() const { return inertia_kgm2_; }
  float moment_arm_m() const { return moment_arm_m_; }
  // This step's axial specific force was predicted from the nominal curve (the reading clipped).
  bool clipped() const { return clipped_; }
  // The axial specific force the estimator used (the reading, or the prediction when clipped).
  float axial_specific_force_mps2() const { return f_axial_mps2_; }

 private:
  void UpdateMassProperties();

  Config config_;  // a copy: the estimator stays valid when its owner is copied
  Vec3 a_W_, v_W_, v_B_;
  float drag_n_ = 0.0f;
  float thrust_n_ = 0.0f;
  float propellant_kg_ = 0.0f;
  float mass_kg_ = 0.0f;
  float cg_m_ = 0.0f;
  float inertia_kgm2_ = 0.0f;
  float moment_arm_m_ = 0.0f;
  float launch_delay_s_ = 0.0f;
  uint32_t curve_hint_ = 0;
  bool clipped_ = false;
  float f_axial_mps2_ = 0.0f;
};

}  // namespace tvc::fw
