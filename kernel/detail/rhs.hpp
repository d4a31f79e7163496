#pragma once
// Right-hand sides of the 3-, 4- and 6-DOF equations of motion, one lane at a time.
// Each is a struct with ICETRAJ_INLINE static functions so that the integrator's `omp simd` lane loop
// inlines them and vectorises (no virtual call, no switch on model type per lane). Every eval()
// takes `lock`: the aerodynamic piece to use (-1: the one the state lies in) and returns the
// piece the state lies in, for discontinuity locking (docs/physics.md: the plate curves jump).
#include <cmath>

#include "kernel/force_inline.hpp"

#include "kernel/aero_table.hpp"
#include "kernel/aero_table6.hpp"
#include "kernel/batch.hpp"
#include "kernel/detail/simd_math.hpp"
#include "kernel/flat_plate.hpp"

namespace icetraj::kernel::detail {

/// Campaign-wide constants seen by every lane.
struct RhsContext {
  double gx = 0, gy = 0, gz = 0;   // m/s^2
  double cd0 = 0.0125;             // 4-DOF side-force coefficient (eqs 3.62-3.63)
  double sphere_cd = 1.0;          // sphere_drag: CD on the reference area
  double quat_gain = 1.0;          // eq 3.45a: lambda = gain (1 - |q|^2)
  const AeroTable1D* table = nullptr;
  const AeroTable6* table6 = nullptr;
};

/// One lane's parameters, loaded from the parameter columns.
struct LaneParams {
  double inv_m, ixx, iyy, izz, ixy, iyz, ixz, jxx, jyy, jzz, jxy, jyz, jxz, area, chord, dx, dy, dz, lf, df, rho;
};

ICETRAJ_INLINE LaneParams loadParams(const double* prm, std::size_t np, std::size_t i) {
  auto p = [&](int c) { return prm[std::size_t(c) * np + i]; };
  return {p(par::kInvMass), p(par::kIxx), p(par::kIyy), p(par::kIzz), p(par::kIxy), p(par::kIyz), p(par::kIxz),
          p(par::kJxx),    p(par::kJyy), p(par::kJzz), p(par::kJxy), p(par::kJyz), p(par::kJxz), p(par::kArea),
          p(par::kChord),  p(par::kDampX), p(par::kDampY), p(par::kDampZ), p(par::kLiftFactor), p(par::kDragFactor),
          p(par::kAirDensity)};
}

// ---- Aerodynamics of 3/4-DOF fragments: CL, CD, Cm (and CSF) from (sin alpha, cos alpha) ----

struct Aero34FlatPlate {
  static constexpr bool kPieces = true;
  static constexpr bool kLiftDrag = true;
  ICETRAJ_INLINE static double coeffs(const RhsContext& cx, double sa, double ca, double lock, double& cl, double& cd,
                              double& cm, double& csf) {
    const int pa = flat_plate::pieceOf(sa, ca);
    const int p = lock < 0 ? pa : static_cast<int>(lock);
    flat_plate::coefficients(p, sa, ca, cl, cd, cm);
    csf = cx.cd0;
    return static_cast<double>(pa);
  }
  ICETRAJ_INLINE static double exitValue(double piece, double sa, double ca) {
    return flat_plate::exitFunction(static_cast<int>(piece), sa, ca);
  }
};

struct Aero34Table {
  static constexpr bool kPieces = false;
  static constexpr bool kLiftDrag = true;
  ICETRAJ_INLINE static double coeffs(const RhsContext& cx, double sa, double ca, double, double& cl, double& cd,
                              double& cm, double& csf) {
    const AeroCoeffs1 k = cx.table->eval(std::atan2(sa, ca));
    cl = k.cl;
    cd = k.cd;
    cm = k.cm;
    csf = k.csf;
    return 0.0;
  }
  ICETRAJ_INLINE static double exitValue(double, double, double) { return -1.0; }
};

struct Aero34Sphere {  // drag along the full relative velocity, no lift, no moment
  static constexpr bool kPieces = false;
  static constexpr bool kLiftDrag = false;
  static constexpr bool kDrag = true;
  ICETRAJ_INLINE static double exitValue(double, double, double) { return -1.0; }
};

struct Aero34None {
  static constexpr bool kPieces = false;
  static constexpr bool kLiftDrag = false;
  static constexpr bool kDrag = false;
  ICETRAJ_INLINE static double exitValue(double, double, double) { return -1.0; }
};

/// 3-DOF (eqs 3.29-3.35) and 4-DOF (eqs 3.36-3.39) with aerodynamics A.
/// State: x y z u v w delta delta_rate (3-DOF keeps z = w = 0).
template <class A, bool k4Dof>
struct Rhs34 {
  static constexpr int kDim = 8;
  static constexpr bool kPieces = A::kPieces;

  /// sin and cos of alpha = delta - gamma (eq 3.35), gamma = atan2(Vy, Vx) (eq 3.34, four-quadrant).
  ICETRAJ_INLINE static void angleOfAttack(const double* s, double wx, double wy, double& sa, double& ca, double& vp,
                                   double& vx, double& vy) {
    vx = s[col::kU] - wx;  // eq 3.33: V = V_ice - W
    vy = s[col::kV] - wy;
    const double vp2 = vx * vx + vy * vy;
    vp = std::sqrt(vp2);
    const double inv = vp > 0.0 ? 1.0 / vp : 0.0;
    const double cg = vp > 0.0 ? vx * inv : 1.0;
    const double sg = vy * inv;
    double sd, cd;
    sincosSimd(s[col::kDelta], sd, cd);
    sa = sd * cg - cd * sg;
    ca = cd * cg + sd * sg;
  }

  ICETRAJ_INLINE static double eval(const RhsContext& cx, const double* s, double wx, double wy, double wz, double rho,
                            const LaneParams& p, double lock, double* k) {
    double sa, ca, vp, vx, vy;
    angleOfAttack(s, wx, wy, sa, ca, vp, vx, vy);
    const double vz = k4Dof ? s[col::kW] - wz : 0.0;
    double ax = 0, ay = 0, az = 0, moment = 0, piece = 0;
    if constexpr (A::kLiftDrag) {
      double cl, cd, cm, csf;
      piece = A::coeffs(cx, sa, ca, lock, cl, cd, cm, csf);
      cl *= p.lf;
      cd *= p.df;
      // L sin(gamma) = (rho/2) Vp^2 S CL Vy/Vp: no trigonometry of gamma is needed.
      const double qs = 0.5 * rho * vp * p.area;
      ax = -qs * (cl * vy + cd * vx) * p.inv_m;  // eq 3.29
      ay = qs * (cl * vx - cd * vy) * p.inv_m;   // eq 3.30
      moment = qs * vp * p.chord * cm;           // eq 3.57
      if constexpr (k4Dof) az = -0.5 * rho * vz * std::fabs(vz) * p.area * csf * p.inv_m;  // eq 3.63, opposes Vz
    } else if constexpr (A::kDrag) {
      const double vmag = std::sqrt(vp * vp + vz * vz);
      const double kd = -0.5 * rho * vmag * p.area * cx.sphere_cd * p.df * p.inv_m;
      ax = kd * vx;
      ay = kd * vy;
      az = kd * vz;
    }
    k[col::kX] = s[col::kU];
    k[col::kY] = s[col::kV];
    k[col::kZ] = k4Dof ? s[col::kW] : 0.0;
    k[col::kU] = ax + cx.gx;  // eq 3.31
    k[col::kV] = ay + cx.gy;
    k[col::kW] = k4Dof ? az + cx.gz : 0.0;
    k[col::kDelta] = s[col::kDeltaRate];
    k[col::kDeltaRate] = (moment - p.dy * s[col::kDeltaRate]) * p.jyy;  // eq 3.32
    return piece;
  }

  ICETRAJ_INLINE static double exitValue(const double* s, double wx, double wy, double, double piece) {
    double sa, ca, vp, vx, vy;
    angleOfAttack(s, wx, wy, sa, ca, vp, vx, vy);
    return A::exitValue(piece, sa, ca);
  }
  ICETRAJ_INLINE static double pieceAt(const double* s, double wx, double wy, double) {
    double sa, ca, vp, vx, vy;
    angleOfAttack(s, wx, wy, sa, ca, vp, vx, vy);
    return static_cast<double>(flat_plate::pieceOf(sa, ca));
  }
};

// ---- 6-DOF aerodynamics: body force and moment coefficients from the body relative velocity ----

struct Aero6FlatPlate {
  static constexpr bool kPieces = true;
  static constexpr bool kAero = true;
  ICETRAJ_INLINE static double coeffs(const RhsContext&, const double* vb, double lock, double lf, double df, double* cf,
                              double* cm) {
    const double vp = std::sqrt(vb[0] * vb[0] + vb[1] * vb[1]);
    const int pa = flat_plate::piece6(std::fabs(vb[2]), vp);
    const int p = lock < 0 ? pa : static_cast<int>(lock);
    double cl, cd, cmm;
    flat_plate::coefficients6(p, vb, cf, cm, cl, cd, cmm, lf, df);
    return static_cast<double>(pa);
  }
  ICETRAJ_INLINE static double exitValue(double piece, const double* vb) {
    return flat_plate::exitFunction6(static_cast<int>(piece), std::fabs(vb[2]), std::sqrt(vb[0] * vb[0] + vb[1] * vb[1]));
  }
  ICETRAJ_INLINE static double pieceAt(const double* vb) {
    return flat_plate::piece6(std::fabs(vb[2]), std::sqrt(vb[0] * vb[0] + vb[1] * vb[1]));
  }
};

struct Aero6Table {
  static constexpr bool kPieces = false;
  static constexpr bool kAero = true;
  ICETRAJ_INLINE static double coeffs(const RhsContext& cx, const double* vb, double, double, double df, double* cf,
                              double* cm) {
    // A table has no CL/CD split: the drag factor scales the whole force.
    cx.table6->bodyCoefficients(vb, cf, cm);
    for (int j = 0; j < 3; ++j) cf[j] *= df;
    return 0.0;
  }
  ICETRAJ_INLINE static double exitValue(double, const double*) { return -1.0; }
  ICETRAJ_INLINE static double pieceAt(const double*) { return 0.0; }
};

struct Aero6Sphere {
  static constexpr bool kPieces = false;
  static constexpr bool kAero = true;
  ICETRAJ_INLINE static double coeffs(const RhsContext& cx, const double* vb, double, double, double df, double* cf,
                              double* cm) {
    const double v = std::sqrt(vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]);
    const double inv = v > 0.0 ? 1.0 / v : 0.0;
    for (int j = 0; j < 3; ++j) {
      cf[j] = -df * cx.sphere_cd * vb[j] * inv;
      cm[j] = 0.0;
    }
    return 0.0;
  }
  ICETRAJ_INLINE static double exitValue(double, const double*) { return -1.0; }
  ICETRAJ_INLINE static double pieceAt(const double*) { return 0.0; }
};

struct Aero6None {
  static constexpr bool kPieces = false;
  static constexpr bool kAero = false;
  ICETRAJ_INLINE static double coeffs(const RhsContext&, const double*, double, double, double, double* cf, double* cm) {
    for (int j = 0; j < 3; ++j) cf[j] = cm[j] = 0.0;
    return 0.0;
  }
  ICETRAJ_INLINE static double exitValue(double, const double*) { return -1.0; }
  ICETRAJ_INLINE static double pieceAt(const double*) { return 0.0; }
};

/// 6-DOF (eqs 3.40-3.45). State: x y z u v w q1 q2 q3 q4 P Q R.
template <class A>
struct Rhs6 {
  static constexpr int kDim = 13;
  static constexpr bool kPieces = A::kPieces;

  /// Relative velocity in body axes, v_b = M^T (V_ice - W), M of eq B12.
  ICETRAJ_INLINE static void bodyVelocity(const double* s, double wx, double wy, double wz, double* vb) {
    const double a = s[col::kQ1], b = s[col::kQ2], c = s[col::kQ3], d = s[col::kQ4];
    const double vx = s[col::kU] - wx, vy = s[col::kV] - wy, vz = s[col::kW] - wz;
    const double m00 = a * a + b * b - c * c - d * d, m01 = 2 * (b * c - a * d), m02 = 2 * (a * c + b * d);
    const double m10 = 2 * (b * c + a * d), m11 = a * a - b * b + c * c - d * d, m12 = 2 * (c * d - a * b);
    const double m20 = 2 * (b * d - a * c), m21 = 2 * (c * d + a * b), m22 = a * a - b * b - c * c + d * d;
    vb[0] = m00 * vx + m10 * vy + m20 * vz;
    vb[1] = m01 * vx + m11 * vy + m21 * vz;
    vb[2] = m02 * vx + m12 * vy + m22 * vz;
  }

  ICETRAJ_INLINE static double eval(const RhsContext& cx, const double* s, double wx, double wy, double wz, double rho,
                            const LaneParams& p, double lock, double* k) {
    const double a = s[col::kQ1], b = s[col::kQ2], c = s[col::kQ3], d = s[col::kQ4];
    const double P = s[col::kP], Q = s[col::kQ], R = s[col::kR];
    const double vx = s[col::kU] - wx, vy = s[col::kV] - wy, vz = s[col::kW] - wz;  // eq 3.33
    // Direction cosines, eq B12 (body to inertial).
    const double m00 = a * a + b * b - c * c - d * d, m01 = 2 * (b * c - a * d), m02 = 2 * (a * c + b * d);
    const double m10 = 2 * (b * c + a * d), m11 = a * a - b * b + c * c - d * d, m12 = 2 * (c * d - a * b);
    const double m20 = 2 * (b * d - a * c), m21 = 2 * (c * d + a * b), m22 = a * a - b * b - c * c + d * d;
    double vb[3] = {m00 * vx + m10 * vy + m20 * vz, m01 * vx + m11 * vy + m21 * vz, m02 * vx + m12 * vy + m22 * vz};
    double cf[3], cmc[3];
    const double piece = A::coeffs(cx, vb, lock, p.lf, p.df, cf, cmc);
    double fb[3] = {0, 0, 0}, mb[3] = {0, 0, 0};
    if constexpr (A::kAero) {
      const double qs = 0.5 * rho * (vx * vx + vy * vy + vz * vz) * p.area;  // eqs 3.56-3.57
      const double qsc = qs * p.chord;
      for (int j = 0; j < 3; ++j) {
        fb[j] = qs * cf[j];
        mb[j] = qsc * cmc[j];
      }
    }
    // Damping about each body axis (docs/physics.md: -Cdamp omega per axis).
    mb[0] -= p.dx * P;
    mb[1] -= p.dy * Q;
    mb[2] -= p.dz * R;
    // Eq 3.40: body force rotated to the inertial frame.
    k[col::kX] = s[col::kU];
    k[col::kY] = s[col::kV];
    k[col::kZ] = s[col::kW];
    k[col::kU] = (m00 * fb[0] + m01 * fb[1] + m02 * fb[2]) * p.inv_m + cx.gx;
    k[col::kV] = (m10 * fb[0] + m11 * fb[1] + m12 * fb[2]) * p.inv_m + cx.gy;
    k[col::kW] = (m20 * fb[0] + m21 * fb[1] + m22 * fb[2]) * p.inv_m + cx.gz;
    // Eq 3.44: omega' = I^-1 (M - omega x I omega), full inertia matrix.
    const double hx = p.ixx * P + p.ixy * Q + p.ixz * R;
    const double hy = p.ixy * P + p.iyy * Q + p.iyz * R;
    const double hz = p.ixz * P + p.iyz * Q + p.izz * R;
    const double ex = mb[0] - (Q * hz - R * hy);
    const double ey = mb[1] - (R * hx - P * hz);
    const double ez = mb[2] - (P * hy - Q * hx);
    k[col::kP] = p.jxx * ex + p.jxy * ey + p.jxz * ez;
    k[col::kQ] = p.jxy * ex + p.jyy * ey + p.jyz * ez;
    k[col::kR] = p.jxz * ex + p.jyz * ey + p.jzz * ez;
    // Eq 3.45a with the drift-correction gain lambda = gain (1 - |q|^2).
    const double lam = cx.quat_gain * (1.0 - (a * a + b * b + c * c + d * d));
    k[col::kQ1] = -0.5 * (b * P + c * Q + d * R) + lam * a;
    k[col::kQ2] = 0.5 * (a * P + c * R - d * Q) + lam * b;
    k[col::kQ3] = 0.5 * (a * Q + d * P - b * R) + lam * c;
    k[col::kQ4] = 0.5 * (a * R + b * Q - c * P) + lam * d;
    return piece;
  }

  ICETRAJ_INLINE static double exitValue(const double* s, double wx, double wy, double wz, double piece) {
    double vb[3];
    bodyVelocity(s, wx, wy, wz, vb);
    return A::exitValue(piece, vb);
  }
  ICETRAJ_INLINE static double pieceAt(const double* s, double wx, double wy, double wz) {
    double vb[3];
    bodyVelocity(s, wx, wy, wz, vb);
    return A::pieceAt(vb);
  }
};

}  // namespace icetraj::kernel::detail
