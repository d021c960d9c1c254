// Small single-precision vector and quaternion helpers for the flight software.
//
// Conventions (docs/DESIGN.md, "Frames" and "Quaternions"): quaternions are Hamilton, scalar first
// [w, x, y, z]; the attitude q_WB maps body vectors to the launch frame, v_W = q_WB (x) v_B (x)
// q_WB*, and launch-frame vectors go to the body with q_WB* (x) v_W (x) q_WB. Float throughout: the
// Cortex-M7's single-precision FPU is the fast path, and float carries the sensors' resolution.
#pragma once

#include <cmath>

namespace tvc::fw {

struct Vec3 {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
};

struct Quat {
  float w = 1.0f;
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(float s, const Vec3& v) { return {s * v.x, s * v.y, s * v.z}; }
inline float Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float Norm(const Vec3& v) { return std::sqrt(Dot(v, v)); }
inline bool IsFinite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

inline Quat operator*(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
inline Quat Conjugate(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
inline float Norm(const Quat& q) {
  return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
}
inline bool IsFinite(const Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

// Unit quaternion in the direction of q; identity when q is not finite or (nearly) zero.
inline Quat Normalized(const Quat& q) {
  const float n = Norm(q);
  if (!std::isfinite(n) || n < 1e-6f) return {};
  const float inv = 1.0f / n;
  return {q.w * inv, q.x * inv, q.y * inv, q.z * inv};
}

// v_W = q (x) v_B (x) q*, written out (t = 2 vec(q) x v; v' = v + w t + vec(q) x t).
inline Vec3 Rotate(const Quat& q, const Vec3& v) {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = 2.0f * Cross(u, v);
  return v + q.w * t + Cross(u, t);
}

// v_B = q* (x) v_W (x) q.
inline Vec3 RotateInverse(const Quat& q, const Vec3& v) { return Rotate(Conjugate(q), v); }

// The rotation by the rotation vector r (axis * angle), exactly: exp(r / 2).
inline Quat FromRotationVector(const Vec3& r) {
  const float angle = Norm(r);
  if (angle < 1e-6f) return Normalized({1.0f, 0.5f * r.x, 0.5f * r.y, 0.5f * r.z});
  const float s = std::sin(0.5f * angle) / angle;
  return {std::cos(0.5f * angle), s * r.x, s * r.y, s * r.z};
}

}  // namespace tvc::fw
