#include "tvc/fw/vertical_filter.hpp"

#include <cmath>

namespace tvc::fw {

void VerticalFilter::Reset(float h_m, float v_mps, float sigma_h_m, float sigma_v_mps) {
  h_ = std::isfinite(h_m) ? h_m : 0.0f;
  v_ = std::isfinite(v_mps) ? v_mps : 0.0f;
  p_hh_ = std::isfinite(sigma_h_m) ? sigma_h_m * sigma_h_m : 1.0f;
  p_vv_ = std::isfinite(sigma_v_mps) ? sigma_v_mps * sigma_v_mps : 1.0f;
  p_hv_ = 0.0f;
}

void VerticalFilter::Predict(float a_mps2, float sigma_a_mps2, float dt_s) {
  if (!std::isfinite(a_mps2) || !std::isfinite(sigma_a_mps2) || !std::isfinite(dt_s) ||
      dt_s <= 0.0f)
    return;
  const float h = h_ + v_ * dt_s + 0.5f * a_mps2 * dt_s * dt_s;
  const float v = v_ + a_mps2 * dt_s;
  const float q = sigma_a_mps2 * sigma_a_mps2;
  const float g_h = 0.5f * dt_s * dt_s, g_v = dt_s;
  // F P F^T + q G G^T.
  const float p_hh = p_hh_ + 2.0f * dt_s * p_hv_ + dt_s * dt_s * p_vv_ + q * g_h * g_h;
  const float p_hv = p_hv_ + dt_s * p_vv_ + q * g_h * g_v;
  const float p_vv = p_vv_ + q * g_v * g_v;
  if (!std::isfinite(h) || !std::isfinite(v) || !std::isfinite(p_hh) || !std::isfinite(p_hv) ||
      !std::isfinite(p_vv))
    return;
  h_ = h;
  v_ = v;
  p_hh_ = p_hh;
  p_hv_ = p_hv;
  p_vv_ = p_vv;
}

bool VerticalFilter::Update(float z_m, float r_m2, float gate_sigma) {
  if (!std::isfinite(z_m) || !std::isfinite(r_m2) || r_m2 <= 0.0f) return false;
  const float y = z_m - h_;
  const float s = p_hh_ + r_m2;
  last_nis_ = y * y / s;
  if (!(last_nis_ <= gate_sigma * gate_sigma)) return false;
  const float k_h = p_hh_ / s, k_v = p_hv_ / s;
  const float h = h_ + k_h * y;
  const float v = v_ + k_v * y;
  // (I - K H) P with H = (1, 0).
  const float p_hh = (1.0f - k_h) * p_hh_;
  const float p_hv = (1.0f - k_h) * p_hv_;
  const float p_vv = p_vv_ - k_v * p_hv_;
  if (!std::isfinite(h) || !std::isfinite(v) || !(p_hh >= 0.0f) || !(p_vv >= 0.0f)) return false;
  h_ = h;
  v_ = v;
  p_hh_ = p_hh;
  p_hv_ = p_hv;
  p_vv_ = p_vv;
  return true;
}

float VerticalFilter::sigma_height_m() const { return std::sqrt(p_hh_ > 0.0f ? p_hh_ : 0.0f); }
float VerticalFilter::sigma_speed_mps() const { return std::sqrt(p_vv_ > 0.0f ? p_vv_ : 0.0f); }

}  // namespace tvc::fw
