// Vertical Kalman filter: the height above the pad and the vertical speed from the barometer and,
// when it can be trusted, the accelerometer (the fusion AltOS flies on its TeleMega, reduced to
// the two states apogee and main detection need).
//
// State x = (h, v): height above the pad [m] and vertical speed [m/s], covariance P.
// Predict over dt with the vertical acceleration a (the estimator's inertial a_W,z while the IMU
// is trusted, or a model of the phase of flight otherwise) and its uncertainty sigma_a, taken as
// white over the step (the discrete white-noise acceleration model):
//   h <- h + v dt + a dt^2 / 2,  v <- v + a dt,
//   P <- F P F^T + sigma_a^2 G G^T,  F = [[1, dt], [0, 1]],  G = (dt^2 / 2, dt).
// Update with a barometer height z of variance r: innovation y = z - h, S = P_hh + r; a reading
// with y^2 > gate^2 S is rejected (a spike, a stuck or failed sensor: the caller counts
// rejections and decides what to trust); otherwise K = P H^T / S, x <- x + K y, P <- (I - K H) P
// in the Joseph-free form, then symmetrised.
// Float throughout; every input is checked, and a non-finite result resets the filter to its
// last finite state, so a NaN never propagates.
#pragma once

namespace tvc::fw {

class VerticalFilter {
 public:
  // Height h and speed v known to within sigma_h and sigma_v.
  void Reset(float h_m, float v_mps, float sigma_h_m, float sigma_v_mps);
  void Predict(float a_mps2, float sigma_a_mps2, float dt_s);
  // True when the reading was used, false when it was rejected by the gate (or not finite).
  bool Update(float z_m, float r_m2, float gate_sigma);
  // The innovation's normalised square y^2 / S of the last Update call (used or not).
  float last_normalised_innovation() const { return last_nis_; }

  float height_m() const { return h_; }
  float speed_mps() const { return v_; }
  float sigma_height_m() const;
  float sigma_speed_mps() const;

 private:
  float h_ = 0.0f, v_ = 0.0f;
  float p_hh_ = 0.0f, p_hv_ = 0.0f, p_vv_ = 0.0f;
  float last_nis_ = 0.0f;
};

}  // namespace tvc::fw
