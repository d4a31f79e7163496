// The RK4 batch kernel against analytic solutions and against itself (3-DOF vs 4-DOF vs 6-DOF).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kernel/atmosphere.hpp"
#include "kernel/batch.hpp"
#include "kernel/detail/rhs.hpp"
#include "kernel/detail/simd_math.hpp"
#include "kernel/flat_plate.hpp"
#include "kernel/flowfield.hpp"
#include "kernel/integrator.hpp"
#include "kernel/rotation.hpp"

namespace ik = icetraj::kernel;
using ik::col::kDelta;

namespace {

ik::FragmentParams sphereParams(double m, double area) {
  ik::FragmentParams p;
  p.mass = m;
  p.area = area;
  p.chord = 0.1;
  p.inertia = {{{1e-3, 0, 0}, {0, 1e-3, 0}, {0, 0, 1e-3}}};
  return p;
}

double relErr(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }

}  // namespace

TEST(SimdMath, SinCosMatchesLibm) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i < 1000 ? (i - 500) * 0.7853981633974483 : u(rng);
    double s, c;
    ik::detail::sincosSimd(x, s, c);
    worst = std::max({worst, std::fabs(s - std::sin(x)), std::fabs(c - std::cos(x))});
  }
  EXPECT_LT(worst, 4e-16);
}

TEST(Atmosphere, ThesisFlightCondition) {
  // 15000 ft pressure altitude: ISA 57182 Pa, 258.43 K; the thesis flies at -9 degC.
  const auto isa = ik::isaAtmosphere(15000 * 0.3048);
  EXPECT_NEAR(isa.pressure, 57182, 5);
  EXPECT_NEAR(isa.temperature, 258.43, 0.01);
  EXPECT_NEAR(isa.density / 515.378818, 0.0014962, 2e-6);  // slug/ft^3, as docs/case_files.md quotes
  const auto hot = ik::isaAtmosphere(15000 * 0.3048, 264.15);
  EXPECT_NEAR(hot.density, isa.density * isa.temperature / 264.15, 1e-12);
}

TEST(Rotation, EulerQuaternionRoundTripAndMatrices) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(-3.0, 3.0), pit(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const double psi = ang(rng), th = pit(rng), phi = ang(rng);
    const ik::Quat q = ik::quatFromEuler(psi, th, phi);
    const ik::Mat3 a = ik::bodyToInertial(q), b = ik::bodyToInertial(psi, th, phi);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[r][c], b[r][c], 1e-14);  // B12 == B1
    const ik::EulerAngles e = ik::eulerFromQuat(q);
    EXPECT_NEAR(e.psi, psi, 1e-12);
    EXPECT_NEAR(e.theta, th, 1e-12);
    EXPECT_NEAR(e.phi, phi, 1e-12);
  }
}

TEST(Rotation, MatrixQuaternionAndProduct) {
  // quatFromMatrix inverts bodyToInertial (up to the sign of q), and the Hamilton product of two
  // quaternions is the product of their matrices: rotating by b, then by a.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ang(-3.0, 3.0), pit(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const ik::Quat a = ik::quatFromEuler(ang(rng), pit(rng), ang(rng));
    const ik::Quat b = ik::quatFromEuler(ang(rng), pit(rng), ang(rng));
    const ik::Quat back = ik::quatFromMatrix(ik::bodyToInertial(a));
    const double sign = back[0] * a[0] + back[1] * a[1] + back[2] * a[2] + back[3] * a[3] < 0 ? -1.0 : 1.0;
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(sign * back[k], a[k], 1e-14);
    const ik::Mat3 ab = ik::bodyToInertial(ik::quatProduct(a, b)), ma = ik::bodyToInertial(a), mb = ik::bodyToInertial(b);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        double x = 0;
        for (int k = 0; k < 3; ++k) x += ma[r][k] * mb[k][c];
        EXPECT_NEAR(ab[r][c], x, 1e-14);
      }
  }
}

TEST(Integrator, DragOnlySphereReachesTerminalVelocity) {
  // Vertical fall from rest in still air with quadratic drag:
  // v(t) = vt tanh(g t / vt), y(t) = -(vt^2/g) ln cosh(g t / vt), vt = sqrt(2 m g / (rho S CD)).
  const double g = 9.80665, m = 0.5, S = 0.01, rho = 1.2, cd = 0.8;
  const double vt = std::sqrt(2 * m * g / (rho * S * cd));
  for (ik::Model model : {ik::Model::Dof3, ik::Model::Dof4, ik::Model::Dof6}) {
    ik::UniformFlow flow({0, 0, 0});
    ik::IntegratorConfig cfg;
    cfg.model = model;
    cfg.aero = ik::AeroModel::SphereDrag;
    cfg.sphere_drag_coefficient = cd;
    cfg.air_density = rho;
    cfg.gravity = {0, -g, 0};
    cfg.dt = 1e-3;
    cfg.t_max = 30.0;
    ik::Integrator integ(cfg, flow);
    ik::ParticleBatch b(model, 3);
    for (int i = 0; i < 3; ++i) b.set(i, ik::FragmentState{}, sphereParams(m, S));
    integ.run(b);
    EXPECT_EQ(b.status(0), ik::Status::Timeout);
    EXPECT_NEAR(b.event(0).t, 30.0, 1e-9);
    const double t = 30.0;
    const ik::FragmentState s = b.get(0);
    EXPECT_LT(relErr(-s.velocity[1], vt * std::tanh(g * t / vt)), 1e-10) << toString(model);
    EXPECT_LT(relErr(-s.position[1], vt * vt / g * std::log(std::cosh(g * t / vt))), 1e-10);
    EXPECT_LT(relErr(-s.velocity[1], vt), 1e-6);  // terminal
  }
}

namespace {
// Torque-free rigid body, non-principal spin, full inertia tensor.
struct SpinResult {
  double e0, e1, l_err, qnorm_err;
  ik::FragmentState s;
};
SpinResult spin(double dt, double t_end) {
  ik::UniformFlow flow({0, 0, 0});
  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof6;
  cfg.aero = ik::AeroModel::None;
  cfg.gravity = {0, 0, 0};
  cfg.dt = dt;
  cfg.t_max = t_end;
  ik::Integrator integ(cfg, flow);
  ik::ParticleBatch b(ik::Model::Dof6, 1);
  ik::FragmentParams p;
  p.mass = 1;
  p.inertia = {{{2.0e-3, 3.0e-4, -1.0e-4}, {3.0e-4, 1.2e-3, 2.0e-4}, {-1.0e-4, 2.0e-4, 3.1e-3}}};
  ik::FragmentState s0;
  s0.q = ik::quatFromEuler(0.3, -0.4, 1.1);
  s0.body_rates = {12.0, -7.0, 5.0};
  b.set(0, s0, p);
  auto energy_and_l = [&](const ik::FragmentState& s, double& e, std::array<double, 3>& L) {
    const auto& I = p.inertia;
    const auto& w = s.body_rates;
    double h[3];
    for (int r = 0; r < 3; ++r) h[r] = I[r][0] * w[0] + I[r][1] * w[1] + I[r][2] * w[2];
    e = 0.5 * (w[0] * h[0] + w[1] * h[1] + w[2] * h[2]);
    const ik::Mat3 M = ik::bodyToInertial(s.q);
    for (int r = 0; r < 3; ++r) L[r] = M[r][0] * h[0] + M[r][1] * h[1] + M[r][2] * h[2];
  };
  SpinResult r{};
  std::array<double, 3> L0, L1;
  energy_and_l(b.get(0), r.e0, L0);
  double qerr = 0;
  integ.run(b, [&](ik::ParticleBatch& bb) {
    const auto q = bb.get(0).q;
    qerr = std::max(qerr, std::fabs(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1));
  });
  r.s = b.get(0);
  energy_and_l(r.s, r.e1, L1);
  const double ln = std::sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]);
  r.l_err = std::sqrt(std::pow(L1[0] - L0[0], 2) + std::pow(L1[1] - L0[1], 2) + std::pow(L1[2] - L0[2], 2)) / ln;
  r.qnorm_err = qerr;
  return r;
}
}  // namespace

TEST(Integrator, TorqueFreeBodyKeepsEnergyMomentumAndNorm) {
  const SpinResult r = spin(1e-4, 1.0);
  EXPECT_LT(relErr(r.e1, r.e0), 1e-9);
  EXPECT_LT(r.l_err, 1e-9);
  EXPECT_LT(r.qnorm_err, 1e-12);
}

TEST(Integrator, Rk4ErrorFallsSixteenfold) {
  // Smooth case: the torque-free spin. Error against a dt/16 reference; halving dt cuts it ~16x.
  const double T = 0.5;
  const SpinResult ref = spin(1e-3 / 16, T);
  double err[3];
  for (int k = 0; k < 3; ++k) {
    const SpinResult r = spin(1e-3 / (1 << k), T);
    double e = 0;
    for (int j = 0; j < 4; ++j) e = std::max(e, std::fabs(r.s.q[j] - ref.s.q[j]));
    for (int j = 0; j < 3; ++j) e = std::max(e, std::fabs(r.s.body_rates[j] - ref.s.body_rates[j]) / 10);
    err[k] = e;
  }
  EXPECT_NEAR(err[0] / err[1], 16.0, 2.0);
  EXPECT_NEAR(err[1] / err[2], 16.0, 2.5);
}

namespace {
ik::FragmentParams squarePlate() {
  // 5.13 in x 5.13 in x 1.44 in ice plate (thesis Fig 3.27), density 917 kg/m^3.
  const double l = 5.13 * 0.0254, t = 1.44 * 0.0254, rho = 917.0;
  ik::FragmentParams p;
  p.mass = rho * l * l * t;
  const double ixx = p.mass / 12 * (l * l + t * t), izz = p.mass / 6 * l * l;
  p.inertia = {{{ixx, 0, 0}, {0, ixx, 0}, {0, 0, izz}}};
  p.area = l * l;
  p.chord = l;
  return p;
}
ik::IntegratorConfig plateConfig(ik::Model m) {
  ik::IntegratorConfig cfg;
  cfg.model = m;
  cfg.aero = m == ik::Model::Dof6 ? ik::AeroModel::FlatPlate6Dof : ik::AeroModel::FlatPlateEmpirical;
  cfg.air_density = 0.754;
  cfg.gravity = {0, -9.80665, 0};
  return cfg;
}
}  // namespace

TEST(Integrator, FourDofWithoutZMotionEqualsThreeDof) {
  ik::UniformFlow flow({113.18, 0, 0});
  auto c3 = plateConfig(ik::Model::Dof3), c4 = plateConfig(ik::Model::Dof4);
  c3.t_max = c4.t_max = 0.2;
  ik::Integrator i3(c3, flow), i4(c4, flow);
  ik::ParticleBatch b3(ik::Model::Dof3, 5), b4(ik::Model::Dof4, 5);
  for (int i = 0; i < 5; ++i) {
    ik::FragmentState s;
    s.position = {-0.09, 0.12, 0};
    s.delta = 0.4 + 0.5 * i;
    auto p = squarePlate();
    p.damping = {0, 0.0225 * (i % 2), 0};
    b3.set(i, s, p);
    b4.set(i, s, p);
  }
  i3.run(b3);
  i4.run(b4);
  for (int i = 0; i < 5; ++i) {
    const auto a = b3.get(i), b = b4.get(i);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a.position[k], b.position[k]);
      EXPECT_EQ(a.velocity[k], b.velocity[k]);
    }
    EXPECT_EQ(a.delta, b.delta);
  }
}

TEST(Integrator, SixDofPlateRightHandSideIsThreeDofInPlanarMotion) {
  // docs/physics.md: flat_plate_6dof reproduces the 3-DOF model when the motion is planar. Map the
  // 3-DOF plate at delta to body axes x_b = (cos d, sin d, 0), z_b = n = (-sin d, cos d, 0),
  // y_b = z_b x x_b = (0, 0, -1): rotation about inertial z is rotation about -y_b.
  using R3 = ik::detail::Rhs34<ik::detail::Aero34FlatPlate, false>;
  using R6 = ik::detail::Rhs6<ik::detail::Aero6FlatPlate>;
  ik::detail::RhsContext cx;
  cx.gy = -9.80665;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto fp = squarePlate();
  double prm[ik::par::kCount];
  ik::ParticleBatch pb(ik::Model::Dof6, 1);
  ik::FragmentParams p = fp;
  p.damping = {0.02, 0.02, 0.02};
  p.lift_factor = 1.07;
  p.drag_factor = 0.93;
  pb.set(0, ik::FragmentState{}, p);
  for (int c = 0; c < ik::par::kCount; ++c) prm[c] = pb.param(c)[0];
  const ik::detail::LaneParams lp = ik::detail::loadParams(prm, 1, 0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double d = 3.2 * u(rng), rate = 50 * u(rng);
    double s3[8] = {u(rng), u(rng), 0, 100 * u(rng), 100 * u(rng), 0, d, rate};
    // body-to-inertial rotation: columns x_b, y_b, z_b
    const ik::Mat3 M{{{std::cos(d), 0, -std::sin(d)}, {std::sin(d), 0, std::cos(d)}, {0, -1, 0}}};
    // quaternion of M (Shepperd): trace form is safe here since we pick the largest term
    ik::Quat q;
    {
      const double tr = M[0][0] + M[1][1] + M[2][2];
      const double w2 = (1 + tr) / 4, x2 = (1 + M[0][0] - M[1][1] - M[2][2]) / 4;
      const double y2 = (1 - M[0][0] + M[1][1] - M[2][2]) / 4, z2 = (1 - M[0][0] - M[1][1] + M[2][2]) / 4;
      if (w2 >= std::max({x2, y2, z2})) {
        const double w = std::sqrt(w2);
        q = {w, (M[2][1] - M[1][2]) / (4 * w), (M[0][2] - M[2][0]) / (4 * w), (M[1][0] - M[0][1]) / (4 * w)};
      } else if (x2 >= std::max(y2, z2)) {
        const double x = std::sqrt(x2);
        q = {(M[2][1] - M[1][2]) / (4 * x), x, (M[0][1] + M[1][0]) / (4 * x), (M[0][2] + M[2][0]) / (4 * x)};
      } else if (y2 >= z2) {
        const double y = std::sqrt(y2);
        q = {(M[0][2] - M[2][0]) / (4 * y), (M[0][1] + M[1][0]) / (4 * y), y, (M[1][2] + M[2][1]) / (4 * y)};
      } else {
        const double z = std::sqrt(z2);
        q = {(M[1][0] - M[0][1]) / (4 * z), (M[0][2] + M[2][0]) / (4 * z), (M[1][2] + M[2][1]) / (4 * z), z};
      }
    }
    double s6[13] = {s3[0], s3[1], 0, s3[3], s3[4], 0, q[0], q[1], q[2], q[3], 0, -rate, 0};
    double k3[8], k6[13];
    const double wx = 113.18, wy = 3.0;
    const double p3 = R3::eval(cx, s3, wx, wy, 0, 0.754, lp, -1, k3);
    const double p6 = R6::eval(cx, s6, wx, wy, 0, 0.754, lp, -1, k6);
    (void)p3;
    (void)p6;
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(k6[ik::col::kU + k], k3[ik::col::kU + k], 1e-9 * (1 + std::fabs(k3[ik::col::kU + k])));
    EXPECT_NEAR(k6[ik::col::kW], 0.0, 1e-9);
    // delta'' = -Q'
    EXPECT_NEAR(-k6[ik::col::kQ], k3[ik::col::kDeltaRate], 1e-9 * (1 + std::fabs(k3[ik::col::kDeltaRate])));
    EXPECT_NEAR(k6[ik::col::kP], 0.0, 1e-9);
    EXPECT_NEAR(k6[ik::col::kR], 0.0, 1e-9);
  }
}

TEST(Integrator, SwitchLocationConvergesFasterThanBlindStepping) {
  // The plate curves jump at 35 deg. With the switch located in the step, the trajectory
  // converges at high order; stepping blindly across the jump it converges at first order.
  ik::UniformFlow flow({113.18, 0, 0});
  auto run = [&](double dt, bool locate) {
    auto c = plateConfig(ik::Model::Dof3);
    c.dt = dt;
    c.t_max = 0.05;
    c.locate_switches = locate;
    ik::Integrator in(c, flow);
    ik::ParticleBatch b(ik::Model::Dof3, 1);
    ik::FragmentState s;
    s.position = {-0.09, 0.12, 0};
    s.delta = 145.63 * M_PI / 180;
    auto p = squarePlate();
    p.damping = {0, 0.0225, 0};
    b.set(0, s, p);
    in.run(b);
    return b.get(0);
  };
  const auto ref = run(1e-6, true);
  auto err = [&](const ik::FragmentState& s) {
    return std::hypot(s.position[0] - ref.position[0], s.position[1] - ref.position[1]);
  };
  const double located = err(run(1e-4, true)), blind = err(run(1e-4, false));
  const double located2 = err(run(5e-5, true));
  std::printf("switch location: located %.3g m, blind %.3g m, located at dt/2 %.3g m\n", located, blind, located2);
  EXPECT_LT(located, 1e-6);  // metres after 0.05 s at dt = 1e-4 s
  EXPECT_LT(located, 0.1 * blind);
  EXPECT_GT(located / located2, 6.0);  // high order (16 in the limit)
}
