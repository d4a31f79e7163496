#pragma once
// The empirical square-plate aerodynamics of Kohlman & Winn (thesis eqs 3.58-3.61), extended to
// all angles by the symmetries of a thin symmetric plate (docs/physics.md): period 180 deg, CL and Cm
// odd about 0 and 90 deg, CD even about both.
//
// Everything here is written on sin(alpha) and cos(alpha), never alpha itself, so that the
// integrator's lane loops vectorise without trigonometry (measured: 1.7x), and
// with ternaries instead of branches. The curves jump at 35 deg and (for Cm) at 90 deg; each
// smooth stretch between jumps is a "piece", and every function takes the piece explicitly so
// the integrator can hold it fixed over a step and locate the switch (discontinuity locking).
#include <cmath>

#include "kernel/force_inline.hpp"

namespace icetraj::kernel::flat_plate {

inline constexpr double kTan35 = 0.70020753820970977;  // tan(35 deg): the low/high switch
inline constexpr double kClLow = 1.31;                 // eq 3.58, 0 <= alpha <= 35 deg
inline constexpr double kClHigh = 1.17;                // eq 3.58, 35 < alpha <= 90 deg
inline constexpr double kCdLow0 = 1.25 * 0.01;         // eq 3.59
inline constexpr double kCdLow2 = 1.25 * 0.531;
inline constexpr double kCdHigh = 1.25 * 1.17;
inline constexpr double kArmLow = 0.25;                // eq 3.61: centre of pressure at c/4
inline constexpr double kArmHigh = 0.05;               // eq 3.61: ... and at c/20 above 35 deg
/// tan(60 deg): the low piece's formulas are evaluated at |tan alpha| <= this. Locking needs them
/// a little past the 35 deg switch, never far: CD_low grows as tan^2 and is unbounded broadside,
/// where a locked stage can land when the air jumps within a step (a stage point behind a wall
/// gets zero air velocity; the mesh's edge, the freestream). Unclamped, one such stage gave a
/// 6-DOF plate 6e4 rad/s and sent it 0.3 m in a 5e-4 s step past the wall it was striking.
inline constexpr double kTanLowLimit = 1.7320508075688772;

/// The smooth pieces of the 3/4-DOF curves over one 180-deg period of alpha.
enum Piece : int {
  kLow = 0,    // alpha in [-35, 35] deg (mod 180)
  kHighA = 1,  // alpha in (35, 90] deg (mod 180): Cm = +CN/20
  kHighB = 2,  // alpha in (90, 145) deg (mod 180): Cm = -CN/20
};

/// Which piece (s, c) = (sin alpha, cos alpha) lies in.
ICETRAJ_INLINE int pieceOf(double s, double c) {
  const bool low = std::fabs(s) <= kTan35 * std::fabs(c);
  return low ? kLow : (s * c >= 0.0 ? kHighA : kHighB);
}

/// Signed distance-like switching function of piece p at (s, c): negative inside p, zero on its
/// boundary, continuous across it. Used to locate the switch inside a step.
ICETRAJ_INLINE double exitFunction(int p, double s, double c) {
  // In the low piece: |tan a| - tan 35, written without the division.
  if (p == kLow) return std::fabs(s) - kTan35 * std::fabs(c);
  // High pieces: their boundaries are 35 deg (shared with kLow) and 90 deg (between A and B).
  // Fold a into [0, 180): sin >= 0.
  const double sg = s >= 0.0 ? 1.0 : -1.0;
  const double sr = sg * s, cr = sg * c;  // sin, cos of a mod 180
  const double to_low = kTan35 * std::fabs(cr) - sr;   // > 0 means inside the low piece
  const double to_90 = p == kHighA ? -cr : cr;           // A: leaves when cos < 0; B: when cos > 0
  // Near 35 deg cos is large, near 90 deg sin is large, so the two terms never compete.
  return std::fabs(cr) > 0.5 ? to_low : to_90;
}

/// CL, CD, Cm of piece p at (s, c), before the lift and drag factors.
/// The formulas of a piece stay smooth a little beyond it, which locking needs.
ICETRAJ_INLINE void coefficients(int p, double s, double c, double& cl, double& cd, double& cm) {
  // Low piece: evaluate on a_w = alpha wrapped into (-90, 90]: cos(a_w) >= 0.
  const double sw = c >= 0.0 ? s : -s;
  const double cw = std::fabs(c);
  // |tan a_w| <= kTanLowLimit through the divisor: cw while |sw| / cw is within the limit (the
  // same bits as sw / cw), |sw| / kTanLowLimit past it. One multiply and one max more than the
  // division alone (a select on the quotient cost 5% of the 3/4-DOF step).
  const double lim = std::fabs(s) * (1.0 / kTanLowLimit);
  const double den = cw > lim ? cw : lim;
  const double cl_low = kClLow * sw / (den > 1e-300 ? den : 1e-300);
  const double cd_low = kCdLow0 + kCdLow2 * cl_low * cl_low;
  const double cn_low = cd_low * sw + cl_low * cw;  // eq 3.60
  // High pieces: evaluate on a_r = alpha mod 180 in [0, 180): sin(a_r) >= 0.
  const double sr = std::fabs(s);
  const double cr = s >= 0.0 ? c : -c;
  const double cl_high = kClHigh * cr;
  const double cd_high = kCdHigh * sr;
  const double cn_high = cd_high * sr + cl_high * cr;  // eq 3.60, > 0 everywhere
  const bool low = p == kLow;
  // Undo the folding: CL and Cm flip sign with the wrap, CD does not. In the low piece the wrap
  // keeps the sign of (sw, cw) consistent with alpha, so cl_low is already signed; in the high
  // pieces a_r and alpha differ by a multiple of 180 deg, which the period absorbs.
  cl = low ? cl_low : cl_high;
  cd = low ? cd_low : cd_high;
  const double arm = low ? kArmLow : (p == kHighA ? kArmHigh : -kArmHigh);
  cm = arm * (low ? cn_low : cn_high);  // eq 3.61
}

/// Convenience for tests, tables and output: the coefficients at alpha (radians).
struct Coefficients {
  double cl, cd, cm, cn;
};
ICETRAJ_INLINE Coefficients at(double alpha) {
  const double s = std::sin(alpha), c = std::cos(alpha);
  Coefficients k{};
  coefficients(pieceOf(s, c), s, c, k.cl, k.cd, k.cm);
  k.cn = k.cd * std::fabs(s) + k.cl * (s >= 0 ? c : -c);
  return k;
}

// ---- Six-component plate (docs/physics.md, flat_plate_6dof) ----------------------------------
// Body z is the plate normal n. v is the velocity relative to the air in body axes.
// v_n = v.n, v_p = v - v_n n, alpha = atan2(|v_n|, |v_p|) in [0, 90] deg.
// F = q S (-CA u_p - sign(v_n) CN n), M = q S c Cm (-sign(v_n)) (u_p x n), q = rho |v|^2 / 2.

/// Piece of the six-component plate: 0 below 35 deg, 1 above.
ICETRAJ_INLINE int piece6(double vn_abs, double vp_abs) { return vn_abs <= kTan35 * vp_abs ? 0 : 1; }

/// Switching function of piece p: negative inside.
ICETRAJ_INLINE double exitFunction6(int p, double vn_abs, double vp_abs) {
  const double g = vn_abs - kTan35 * vp_abs;
  return p == 0 ? g : -g;
}

/**
 * Body-axis force and moment coefficients of the plate, F / (q S) and M / (q S c), for piece p.
 * @param v   relative velocity in body axes (any magnitude, including 0)
 * @param cf  F / (q S), body axes
 * @param cmv M / (q S c), body axes
 * Also returns the 2D-equivalent CL, CD, Cm (signed as the 3-DOF model would see them).
 */
ICETRAJ_INLINE void coefficients6(int p, const double v[3], double cf[3], double cmv[3], double& cl, double& cd,
                          double& cm, double lift_factor = 1.0, double drag_factor = 1.0) {
  const double vn = v[2];
  const double vn_abs = std::fabs(vn);
  const double vp2 = v[0] * v[0] + v[1] * v[1];
  const double v2 = vp2 + vn * vn;
  // Two square roots and two divisions: the divide unit is the limit here.
  const double vp_abs = std::sqrt(vp2);
  const double vmag = std::sqrt(v2);
  const double inv_v = vmag > 0.0 ? 1.0 / vmag : 0.0;
  const double inv_vp = vp_abs > 0.0 ? 1.0 / vp_abs : 0.0;
  const double sa = vn_abs * inv_v;                   // sin(alpha)
  const double ca = vmag > 0.0 ? vp_abs * inv_v : 1.0;  // cos(alpha)
  const bool low = p == 0;
  // 1.31 tan(alpha), tan(alpha) at most kTanLowLimit (the low piece has |v_p| > 0; a locked stage
  // past the switch may not)
  const double cl_n = kClLow * vn_abs * inv_vp;
  const double cl_low = cl_n > kClLow * kTanLowLimit ? kClLow * kTanLowLimit : cl_n;
  const double cl_v = low ? cl_low : kClHigh * ca;
  const double cd_v = low ? kCdLow0 + kCdLow2 * cl_low * cl_low : kCdHigh * sa;
  // Cm keeps its nominal value; the lift and drag factors scale CL and CD in the forces.
  const double cm_v = (low ? kArmLow : kArmHigh) * (cd_v * sa + cl_v * ca);  // eqs 3.60-3.61
  const double clf = lift_factor * cl_v, cdf = drag_factor * cd_v;
  const double cn = cdf * sa + clf * ca;  // eq 3.60
  // CA u_p = (CA / |v_p|) v_p. High piece: CA = (1.4625 df - 1.17 lf) sin cos, so CA / |v_p| =
  // (...) sin / |v| stays finite broadside. Low piece: |v_p| >= cos(35 deg) |v|.
  const double ca_over_vp =
      low ? (cdf * ca - clf * sa) * inv_vp : (drag_factor * kCdHigh - lift_factor * kClHigh) * sa * inv_v;
  const double sgn = vn >= 0.0 ? 1.0 : -1.0;
  cf[0] = -ca_over_vp * v[0];
  cf[1] = -ca_over_vp * v[1];
  cf[2] = -sgn * cn;
  // u_p x n with n = z: (u_y, -u_x, 0). Broadside (v_p = 0) the direction is undefined: zero.
  cmv[0] = -sgn * cm_v * v[1] * inv_vp;
  cmv[1] = sgn * cm_v * v[0] * inv_vp;
  cmv[2] = 0.0;
  cl = clf;
  cd = cdf;
  cm = cm_v;
}

}  // namespace icetraj::kernel::flat_plate
