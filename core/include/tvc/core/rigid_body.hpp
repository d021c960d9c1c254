// Rigid-body rotational dynamics and quaternion kinematics.
//
// Euler's equations in body axes with the full inertia tensor I (about the CG):
//   I dw_B/dt = tau_B - w_B x (I w_B)                    (gyroscopic term included)
// The inertia-rate term (dI/dt) w is deliberately left out: for a rocket it is mostly cancelled
// by the jet-damping moment of the exhaust (the correct variable-mass equation has both), and both
// are tiny for this motor (mdot ~ 0.03 kg/s). The instantaneous inertia is used at every instant.
// Kinematics: dq_WB/dt = q_WB (x) (0, w_B) / 2 (Hamilton product, q_WB maps body to launch frame).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tvc {

template <class T>
Eigen::Matrix<T, 3, 1> EulerAngularAccel(const Eigen::Matrix<T, 3, 3>& inertia,
                                         const Eigen::Matrix<T, 3, 3>& inertia_inv,
                                         const Eigen::Matrix<T, 3, 1>& w_B,
                                         const Eigen::Matrix<T, 3, 1>& tau_B) {
  return inertia_inv * (tau_B - w_B.cross(inertia * w_B));
}

// Diagonal inertia (principal body axes): no matrix products.
template <class T>
Eigen::Matrix<T, 3, 1> EulerAngularAccelDiag(const Eigen::Matrix<T, 3, 1>& inertia,
                                             const Eigen::Matrix<T, 3, 1>& w_B,
                                             const Eigen::Matrix<T, 3, 1>& tau_B) {
  const Eigen::Matrix<T, 3, 1> h = inertia.cwiseProduct(w_B);
  return (tau_B - w_B.cross(h)).cwiseQuotient(inertia);
}

// Quaternion derivative as (w, x, y, z) coefficients.
template <class T>
Eigen::Matrix<T, 4, 1> QuaternionRate(const Eigen::Matrix<T, 4, 1>& q_wxyz,
                                      const Eigen::Matrix<T, 3, 1>& w_B) {
  const T w = q_wxyz[0], x = q_wxyz[1], y = q_wxyz[2], z = q_wxyz[3];
  const T p = w_B[0], q = w_B[1], r = w_B[2];
  Eigen::Matrix<T, 4, 1> d;
  d[0] = 0.5 * (-x * p - y * q - z * r);
  d[1] = 0.5 * (w * p + y * r - z * q);
  d[2] = 0.5 * (w * q + z * p - x * r);
  d[3] = 0.5 * (w * r + x * q - y * p);
  return d;
}

}  // namespace tvc
