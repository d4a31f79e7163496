#pragma once
// Quaternions and Euler angles (thesis appendix B, docs/physics.md).
// q = (q1, q2, q3, q4), scalar first, rotates body axes into the airplane (inertial) axes.
// Euler angles are yaw psi, pitch theta, roll phi, applied z, then y, then x (Fig B1).
#include <cmath>

#include "kernel/types.hpp"

namespace icetraj::kernel {

/// Body-to-inertial direction cosine matrix from a unit quaternion (eq B12).
inline Mat3 bodyToInertial(const Quat& q) {
  const double a = q[0], b = q[1], c = q[2], d = q[3];
  return {{{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (a * c + b * d)},
           {2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)},
           {2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d}}};
}

/// Body-to-inertial matrix from Euler angles (eq B1: Rz(psi) Ry(theta) Rx(phi)).
inline Mat3 bodyToInertial(double psi, double theta, double phi) {
  const double cps = std::cos(psi), sps = std::sin(psi), cth = std::cos(theta), sth = std::sin(theta);
  const double cph = std::cos(phi), sph = std::sin(phi);
  return {{{cth * cps, sph * sth * cps - cph * sps, cph * sth * cps + sph * sps},
           {cth * sps, sph * sth * sps + cph * cps, cph * sth * sps - sph * cps},
           {-sth, sph * cth, cph * cth}}};
}

/// Quaternion of the Euler angles, derived from eq B1 (q = q_z(psi) q_y(theta) q_x(phi)).
/// The thesis' eqs B17-B20 disagree with its own B1 and B12 (docs/physics.md erratum): not used.
inline Quat quatFromEuler(double psi, double theta, double phi) {
  const double cy = std::cos(psi / 2), sy = std::sin(psi / 2);
  const double cp = std::cos(theta / 2), sp = std::sin(theta / 2);
  const double cr = std::cos(phi / 2), sr = std::sin(phi / 2);
  return {cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr, cy * sp * cr + sy * cp * sr,
          sy * cp * cr - cy * sp * sr};
}

struct EulerAngles {
  double psi, theta, phi;  // rad
};

/// Euler angles of a quaternion (eq 3.45b). The quaternion is normalised first (the thesis'
/// MSC.Easy5 model needed this too, chapter 5). psi and phi use atan2 of the same matrix
/// entries as eq 3.45b's acos-with-sign form: equal where that is defined, and well conditioned.
inline EulerAngles eulerFromQuat(Quat q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q) x /= n;
  const Mat3 m = bodyToInertial(q);
  const double s = std::fmax(-1.0, std::fmin(1.0, -m[2][0]));  // -2(q2 q4 - q1 q3)
  return {std::atan2(m[1][0], m[0][0]), std::asin(s), std::atan2(m[2][1], m[2][2])};
}

/// The unit quaternion (scalar first) of a rotation matrix: bodyToInertial's inverse, up to the
/// sign of q (Shepperd's method: the largest of the four squared components first, for accuracy).
inline Quat quatFromMatrix(const Mat3& m) {
  const double tr = m[0][0] + m[1][1] + m[2][2];
  Quat q;
  if (tr >= m[0][0] && tr >= m[1][1] && tr >= m[2][2]) {
    const double s = 2 * std::sqrt(1 + tr);
    q = {s / 4, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s};
  } else if (m[0][0] >= m[1][1] && m[0][0] >= m[2][2]) {
    const double s = 2 * std::sqrt(1 + m[0][0] - m[1][1] - m[2][2]);
    q = {(m[2][1] - m[1][2]) / s, s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s};
  } else if (m[1][1] >= m[2][2]) {
    const double s = 2 * std::sqrt(1 + m[1][1] - m[0][0] - m[2][2]);
    q = {(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s};
  } else {
    const double s = 2 * std::sqrt(1 + m[2][2] - m[0][0] - m[1][1]);
    q = {(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4};
  }
  return q;
}

/// The Hamilton product a b (scalar first): rotating by b, then by a.
inline Quat quatProduct(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

}  // namespace icetraj::kernel
