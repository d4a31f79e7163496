// Lane events of the RK4 batch kernel: stop-plane crossings located inside the step, t_max,
// impacts on analytic bodies, and lane independence inside a batch. (A lane that fails:
// tests/io/campaign_test.cpp.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "kernel/batch.hpp"
#include "kernel/flat_plate.hpp"
#include "kernel/flowfield.hpp"
#include "kernel/integrator.hpp"
#include "kernel/rotation.hpp"

namespace ik = icetraj::kernel;

namespace {

constexpr double kFt = 0.3048;

ik::FragmentParams lumpParams(double m = 1.0, double area = 0.01) {
  ik::FragmentParams p;
  p.mass = m;
  p.area = area;
  p.chord = 0.1;
  p.inertia = {{{1e-3, 0, 0}, {0, 1e-3, 0}, {0, 0, 1e-3}}};
  return p;
}

/// Vacuum: no aerodynamics, the given gravity, an optional stop plane.
ik::IntegratorConfig vacuum(ik::Model model, double dt, double t_max, const ik::Vec3& g) {
  ik::IntegratorConfig cfg;
  cfg.model = model;
  cfg.aero = ik::AeroModel::None;
  cfg.gravity = g;
  cfg.dt = dt;
  cfg.t_max = t_max;
  return cfg;
}

double dot(const ik::Vec3& a, const ik::Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

const char* name(ik::Model m) { return m == ik::Model::Dof3 ? "3dof" : m == ik::Model::Dof4 ? "4dof" : "6dof"; }

struct Flight {
  ik::Status status;
  ik::LaneEvent event;
  double t_end;  // the lane's clock after its last step (the end of the step that ended it)
  std::int64_t steps;
};

Flight fly(const ik::IntegratorConfig& cfg, const ik::FlowField& flow, const ik::FragmentState& s0,
           const ik::FragmentParams& p = lumpParams()) {
  ik::Integrator integ(cfg, flow);
  ik::ParticleBatch b(cfg.model, 1);
  b.set(0, s0, p);
  const std::int64_t n = integ.run(b);
  return {b.status(0), b.event(0), b.time()[0], n};
}

}  // namespace

// ---- stop-plane crossings -------------------------------------------------------------------

TEST(StopPlane, ConstantVelocityCrossingIsExactForAnyStep) {
  // Straight flight in vacuum: x(t) = x0 + v t; the plane x = X is crossed at t* = (X - x0) / vx.
  // The Hermite interpolant of a straight line is the line, so the event is exact, wherever t*
  // falls in the step.
  ik::UniformFlow still({0, 0, 0});
  const ik::Vec3 x0{0.1, -0.2, 0.0}, v{7.3, 1.9, 0.0};
  const double X = 4.321;
  const double tstar = (X - x0[0]) / v[0];
  for (ik::Model model : {ik::Model::Dof3, ik::Model::Dof4, ik::Model::Dof6}) {
    for (double dt : {1e-4, 3.7e-4, 1e-3, 2.9e-3, 0.01, 0.0137, 0.05, 0.1, 0.3}) {
      auto cfg = vacuum(model, dt, 10.0, {0, 0, 0});
      cfg.stop_plane = ik::StopPlane{{X, 0, 0}, {1, 0, 0}};
      ik::FragmentState s;
      s.position = x0;
      s.velocity = v;
      const Flight f = fly(cfg, still, s);
      ASSERT_EQ(f.status, ik::Status::Crossed) << name(model) << " dt " << dt;
      EXPECT_NEAR(f.event.t, tstar, 1e-12) << name(model) << " dt " << dt;
      EXPECT_NEAR(f.event.state.position[0], X, 1e-12) << name(model) << " dt " << dt;
      EXPECT_NEAR(f.event.state.position[1], x0[1] + v[1] * tstar, 1e-12) << name(model) << " dt " << dt;
      EXPECT_EQ(f.event.state.position[2], 0.0);
      // The event velocity is the derivative of the position cubic, (p1 - p0) / h in effect: its
      // rounding grows as |x| eps / dt (8e-12 m/s at dt = 1e-4 s here).
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.event.state.velocity[k], v[k], 1e-14 + 1e-15 * 10 / dt);
      // Inside the step, not at its end: the lane's clock is at the end of the crossing step.
      EXPECT_LE(f.event.t, f.t_end + 1e-12);
      EXPECT_GT(f.event.t, f.t_end - dt - 1e-12);
      EXPECT_EQ(f.steps, static_cast<std::int64_t>(std::ceil(tstar / dt - 1e-9)));
      const double frac = tstar / dt - std::floor(tstar / dt);
      if (frac > 1e-6 && frac < 1 - 1e-6) {
        EXPECT_GT(std::fabs(f.event.t - f.t_end), 1e-6 * dt) << "dt " << dt;
      }
    }
  }
}

TEST(StopPlane, TiltedPlaneCrossing) {
  // Plane through P with normal N (not normalised: the integrator normalises it). Straight flight
  // x0 + v t meets it at t* = N.(P - x0) / N.v.
  ik::UniformFlow still({0, 0, 0});
  const ik::Vec3 P{1.0, 2.0, 0.5}, N{1.0, 1.0, 1.0};
  const ik::Vec3 x0{-0.3, 0.2, -0.1}, v{3.0, 1.0, 2.0};
  ik::Vec3 dp{P[0] - x0[0], P[1] - x0[1], P[2] - x0[2]};
  const double tstar = dot(N, dp) / dot(N, v);
  ASSERT_GT(tstar, 0);
  for (ik::Model model : {ik::Model::Dof4, ik::Model::Dof6}) {
    for (double dt : {1e-4, 7.7e-3, 0.031, 0.25}) {
      auto cfg = vacuum(model, dt, 10.0, {0, 0, 0});
      cfg.stop_plane = ik::StopPlane{P, N};
      ik::FragmentState s;
      s.position = x0;
      s.velocity = v;
      const Flight f = fly(cfg, still, s);
      ASSERT_EQ(f.status, ik::Status::Crossed) << name(model) << " dt " << dt;
      EXPECT_NEAR(f.event.t, tstar, 1e-12) << name(model) << " dt " << dt;
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(f.event.state.position[k], x0[k] + v[k] * tstar, 1e-12) << name(model) << " dt " << dt << " k " << k;
      ik::Vec3 d{f.event.state.position[0] - P[0], f.event.state.position[1] - P[1], f.event.state.position[2] - P[2]};
      EXPECT_NEAR(dot(N, d), 0.0, 1e-12);  // on the plane
    }
  }
  // 3-DOF: a plane tilted in the x-y plane.
  {
    const ik::Vec3 P3{2.0, 1.0, 0.0}, N3{0.6, -0.8, 0.0};
    const ik::Vec3 y0{0.0, 0.0, 0.0}, w{5.0, 0.5, 0.0};
    const double ts = dot(N3, P3) / dot(N3, w);
    for (double dt : {1e-3, 0.0123}) {
      auto cfg = vacuum(ik::Model::Dof3, dt, 10.0, {0, 0, 0});
      cfg.stop_plane = ik::StopPlane{P3, N3};
      ik::FragmentState s;
      s.position = y0;
      s.velocity = w;
      const Flight f = fly(cfg, still, s);
      ASSERT_EQ(f.status, ik::Status::Crossed);
      EXPECT_NEAR(f.event.t, ts, 1e-12);
      EXPECT_NEAR(f.event.state.position[0], w[0] * ts, 1e-12);
      EXPECT_NEAR(f.event.state.position[1], w[1] * ts, 1e-12);
    }
  }
}

TEST(StopPlane, CrossingInMinusXFuselageAxes) {
  // Fuselage axes (docs/physics.md): x forward, the air moves along -x, the inlet plane 45 ft behind
  // the release at x = -45 ft. The fragment flies along -x and crosses the plane from its
  // positive side, with the normal given either way.
  ik::UniformFlow air({-220 * 0.514444, 0, 0});  // not felt: vacuum aerodynamics
  const double X = -45 * kFt;
  const ik::Vec3 x0{0, 0, 0}, v{-113.18, 3.1, 1.7};
  const double tstar = X / v[0];
  for (ik::Model model : {ik::Model::Dof4, ik::Model::Dof6}) {
    for (const ik::Vec3& n : {ik::Vec3{1, 0, 0}, ik::Vec3{-1, 0, 0}}) {
      for (double dt : {1e-4, 1.3e-3}) {
        auto cfg = vacuum(model, dt, 5.0, {0, 0, 0});
        cfg.stop_plane = ik::StopPlane{{X, 0, 0}, n};
        ik::FragmentState s;
        s.position = x0;
        s.velocity = v;
        const Flight f = fly(cfg, air, s);
        ASSERT_EQ(f.status, ik::Status::Crossed) << name(model) << " n " << n[0] << " dt " << dt;
        EXPECT_NEAR(f.event.t, tstar, 1e-12);
        EXPECT_NEAR(f.event.state.position[0], X, 1e-12);
        EXPECT_NEAR(f.event.state.position[1], v[1] * tstar, 1e-12);
        EXPECT_NEAR(f.event.state.position[2], v[2] * tstar, 1e-12);
      }
    }
  }
}

TEST(StopPlane, BallisticParabolaCrossingMatchesClosedForm) {
  // Gravity only: x(t) = x0 + v0 t + g t^2 / 2. RK4 integrates a quadratic exactly, and the
  // cubic Hermite interpolant reproduces it, so crossings match the closed form to rounding.
  ik::UniformFlow still({0, 0, 0});
  const ik::Vec3 x0{0.0, 1.0, 0.0}, v0{12.0, 4.0, 0.0}, g{0.0, -9.80665, 0.0};
  // (a) the vertical plane x = X: t* = X / vx.
  {
    const double X = 9.87;
    const double ts = (X - x0[0]) / v0[0];
    for (double dt : {1e-4, 2.3e-3, 0.017, 0.1}) {
      auto cfg = vacuum(ik::Model::Dof3, dt, 10.0, g);
      cfg.stop_plane = ik::StopPlane{{X, 0, 0}, {1, 0, 0}};
      ik::FragmentState s;
      s.position = x0;
      s.velocity = v0;
      const Flight f = fly(cfg, still, s);
      ASSERT_EQ(f.status, ik::Status::Crossed);
      EXPECT_NEAR(f.event.t, ts, 1e-12) << dt;
      EXPECT_NEAR(f.event.state.position[0], X, 1e-12) << dt;
      EXPECT_NEAR(f.event.state.position[1], x0[1] + v0[1] * ts + 0.5 * g[1] * ts * ts, 1e-12) << dt;
      EXPECT_NEAR(f.event.state.velocity[1], v0[1] + g[1] * ts, 1e-11) << dt;
    }
  }
  // (b) the horizontal plane y = Y: the fragment starts above it, rises, and comes back down
  // through it (the later root of the quadratic).
  {
    const double Y = 0.25;
    // y0 + vy t + gy t^2/2 = Y: t = (-vy - sqrt(vy^2 - 2 gy (y0 - Y))) / gy
    const double ts = (-v0[1] - std::sqrt(v0[1] * v0[1] - 2 * g[1] * (x0[1] - Y))) / g[1];
    for (ik::Model model : {ik::Model::Dof3, ik::Model::Dof4, ik::Model::Dof6}) {
      for (double dt : {1e-4, 2.3e-3, 0.017, 0.1}) {
        auto cfg = vacuum(model, dt, 10.0, g);
        cfg.stop_plane = ik::StopPlane{{0, Y, 0}, {0, 1, 0}};
        ik::FragmentState s;
        s.position = x0;
        s.velocity = v0;
        const Flight f = fly(cfg, still, s);
        ASSERT_EQ(f.status, ik::Status::Crossed);
        EXPECT_NEAR(f.event.t, ts, 1e-12) << name(model) << " dt " << dt;
        EXPECT_NEAR(f.event.state.position[0], x0[0] + v0[0] * ts, 1e-11) << name(model) << " dt " << dt;
        EXPECT_NEAR(f.event.state.position[1], Y, 1e-12) << name(model) << " dt " << dt;
        EXPECT_NEAR(f.event.state.velocity[1], v0[1] + g[1] * ts, 1e-11) << name(model) << " dt " << dt;
      }
    }
  }
  // (c) 3D gravity vector (fuselage axes, gravity +z) and a tilted plane.
  {
    const ik::Vec3 g3{0, 0, 9.80665}, u0{-100.0, 2.0, -3.0}, P{-10.0, 0.0, 0.0}, N{1.0, 0.2, 0.1};
    // N.(u0 t + g t^2/2 - P) = 0: a t^2 + b t + c = 0 with a = N.g/2, b = N.u0, c = -N.P
    const double a = dot(N, g3) / 2, bq = dot(N, u0), c = -dot(N, P);
    const double ts = (-bq - std::sqrt(bq * bq - 4 * a * c)) / (2 * a);
    ASSERT_GT(ts, 0);
    for (ik::Model model : {ik::Model::Dof4, ik::Model::Dof6}) {
      for (double dt : {1e-4, 3.3e-3}) {
        auto cfg = vacuum(model, dt, 10.0, g3);
        cfg.stop_plane = ik::StopPlane{P, N};
        ik::FragmentState s;
        s.velocity = u0;
        const Flight f = fly(cfg, still, s);
        ASSERT_EQ(f.status, ik::Status::Crossed);
        EXPECT_NEAR(f.event.t, ts, 1e-12) << name(model) << " dt " << dt;
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(f.event.state.position[k], u0[k] * ts + 0.5 * g3[k] * ts * ts, 1e-11) << name(model) << " " << k;
      }
    }
  }
}

TEST(StopPlane, FragmentStartingPastThePlaneIsNotStoppedBackwards) {
  // A fragment released downstream of the plane and moving away never crosses it: timeout.
  ik::UniformFlow still({0, 0, 0});
  auto cfg = vacuum(ik::Model::Dof3, 1e-3, 0.1, {0, 0, 0});
  cfg.stop_plane = ik::StopPlane{{1, 0, 0}, {1, 0, 0}};
  ik::FragmentState s;
  s.position = {2, 0, 0};
  s.velocity = {5, 0, 0};
  const Flight f = fly(cfg, still, s);
  EXPECT_EQ(f.status, ik::Status::Timeout);
}

// ---- t_max ----------------------------------------------------------------------------------

TEST(Timeout, StatusTimeoutAtTmaxWithFinalState) {
  ik::UniformFlow still({0, 0, 0});
  const ik::Vec3 x0{0.5, 2.0, 0.0}, v0{3.0, 1.0, 0.0}, g{0, -9.80665, 0};
  for (ik::Model model : {ik::Model::Dof3, ik::Model::Dof4, ik::Model::Dof6}) {
    const double dt = 1e-3, tmax = 0.25;  // 250 steps
    auto cfg = vacuum(model, dt, tmax, g);
    cfg.stop_plane = ik::StopPlane{{100, 0, 0}, {1, 0, 0}};  // never reached
    ik::Integrator integ(cfg, still);
    ik::ParticleBatch b(model, 1);
    ik::FragmentState s;
    s.position = x0;
    s.velocity = v0;
    b.set(0, s, lumpParams());
    const std::int64_t n = integ.run(b);
    EXPECT_EQ(n, 250) << name(model);
    ASSERT_EQ(b.status(0), ik::Status::Timeout) << name(model);
    EXPECT_NEAR(b.event(0).t, tmax, 1e-12);
    const ik::FragmentState fin = b.get(0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(b.event(0).state.position[k], fin.position[k]);  // the final state
      EXPECT_EQ(b.event(0).state.velocity[k], fin.velocity[k]);
      EXPECT_NEAR(fin.position[k], x0[k] + v0[k] * tmax + 0.5 * g[k] * tmax * tmax, 1e-12);
    }
  }
  // t_max not on the step grid: the lane runs to the first step end at or past t_max.
  {
    const double dt = 1e-3, tmax = 0.0505;
    auto cfg = vacuum(ik::Model::Dof3, dt, tmax, g);
    ik::FragmentState s;
    s.velocity = v0;
    const Flight f = fly(cfg, still, s);
    ASSERT_EQ(f.status, ik::Status::Timeout);
    EXPECT_GE(f.event.t, tmax - 1e-12);
    EXPECT_LT(f.event.t, tmax + dt);
    EXPECT_NEAR(f.event.state.position[0], v0[0] * f.event.t, 1e-12);
  }
}

// ---- analytic flowfields --------------------------------------------------------------------

TEST(AnalyticFlow, CylinderPotentialFlow) {
  const double a = 0.5, U = 10.0;
  const ik::Vec3 c{1.0, 2.0, 0.0};
  // Freestream along +x, and a rotated one: the pattern turns with it.
  for (const ik::Vec3& u : {ik::Vec3{U, 0, 0}, ik::Vec3{0.6 * U, 0.8 * U, 0}}) {
    ik::CylinderFlow flow(u, a, c);
    const double phi0 = std::atan2(u[1], u[0]);
    double vmax = 0;
    for (int k = 0; k < 720; ++k) {
      const double th = 2 * M_PI * k / 720;  // measured from the freestream direction
      const double ang = phi0 + th;
      const ik::Vec3 p{c[0] + a * std::cos(ang), c[1] + a * std::sin(ang), 0.7};
      const ik::Vec3 w = flow.velocityAt(p);
      const double sp = std::hypot(w[0], w[1]);
      // surface speed 2 U |sin(theta)|, tangential (no flow through the wall)
      EXPECT_NEAR(sp, 2 * U * std::fabs(std::sin(th)), 1e-12 * U) << th;
      EXPECT_NEAR(w[0] * std::cos(ang) + w[1] * std::sin(ang), 0.0, 1e-12 * U);
      EXPECT_EQ(w[2], 0.0);
      vmax = std::max(vmax, sp);
    }
    EXPECT_NEAR(vmax, 2 * U, 1e-12 * U);
    // shoulders 2 U, stagnation points 0
    const ik::Vec3 sh = flow.velocityAt({c[0] - a * std::sin(phi0), c[1] + a * std::cos(phi0), 0});
    EXPECT_NEAR(std::hypot(sh[0], sh[1]), 2 * U, 1e-12 * U);
    // at the shoulder the air moves with the freestream, twice as fast
    EXPECT_NEAR(sh[0], 2 * u[0], 1e-12 * U);
    EXPECT_NEAR(sh[1], 2 * u[1], 1e-12 * U);
    for (double s : {-1.0, 1.0}) {
      const ik::Vec3 st = flow.velocityAt({c[0] + s * a * std::cos(phi0), c[1] + s * a * std::sin(phi0), 0});
      EXPECT_NEAR(std::hypot(st[0], st[1]), 0.0, 1e-12 * U);
    }
    // far field -> freestream, with the dipole's 1/r^2 decay
    for (double r : {1e2, 1e4}) {
      for (int k = 0; k < 8; ++k) {
        const double ang = 0.3 + k * M_PI / 4;
        const ik::Vec3 w = flow.velocityAt({c[0] + r * a * std::cos(ang), c[1] + r * a * std::sin(ang), 0});
        EXPECT_NEAR(w[0], u[0], 1.01 * U / (r * r));
        EXPECT_NEAR(w[1], u[1], 1.01 * U / (r * r));
      }
    }
    // the batch query agrees with velocityAt, and flags the inside as a wall
    std::vector<double> x{c[0] + 0.9 * a, c[0] + 1.1 * a, c[0], c[0] + 3 * a}, y{c[1], c[1], c[1] - 0.5 * a, c[1] + a};
    std::vector<double> z(4, 0.0), uu(4), vv(4), ww(4), rho(4);
    std::vector<std::int32_t> cell(4, -1);
    std::vector<std::uint8_t> active(4, 1), flag(4, 99);
    ik::FlowQuery q;
    q.n = 4;
    q.x = x.data();
    q.y = y.data();
    q.z = z.data();
    q.active = active.data();
    q.u = uu.data();
    q.v = vv.data();
    q.w = ww.data();
    q.rho = rho.data();
    q.cell = cell.data();
    q.flag = flag.data();
    flow.sample(q);
    const std::uint8_t want[4] = {ik::kFlowWall, ik::kFlowOk, ik::kFlowWall, ik::kFlowOk};
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(flag[i], want[i]) << i;
      const ik::Vec3 w = flow.velocityAt({x[i], y[i], z[i]});
      EXPECT_EQ(uu[i], w[0]);
      EXPECT_EQ(vv[i], w[1]);
    }
  }
}

TEST(AnalyticFlow, SpherePotentialFlow) {
  const double a = 0.3, U = 20.0;
  const ik::Vec3 c{0.5, -1.0, 2.0};
  for (const ik::Vec3& u : {ik::Vec3{U, 0, 0}, ik::Vec3{0, 0.6 * U, -0.8 * U}}) {
    ik::SphereFlow flow(u, a, c);
    const ik::Vec3 e{u[0] / U, u[1] / U, u[2] / U};
    // an orthonormal pair perpendicular to e
    ik::Vec3 t1 = std::fabs(e[0]) < 0.9 ? ik::Vec3{0, -e[2], e[1]} : ik::Vec3{-e[1], e[0], 0};
    const double n1 = std::sqrt(dot(t1, t1));
    for (double& x : t1) x /= n1;
    const ik::Vec3 t2{e[1] * t1[2] - e[2] * t1[1], e[2] * t1[0] - e[0] * t1[2], e[0] * t1[1] - e[1] * t1[0]};
    double vmax = 0;
    for (int i = 0; i <= 36; ++i) {
      const double th = M_PI * i / 36;  // polar angle from the freestream direction
      for (int j = 0; j < 12; ++j) {
        const double ph = 2 * M_PI * j / 12;
        ik::Vec3 nrm;
        for (int k = 0; k < 3; ++k)
          nrm[k] = std::cos(th) * e[k] + std::sin(th) * (std::cos(ph) * t1[k] + std::sin(ph) * t2[k]);
        const ik::Vec3 p{c[0] + a * nrm[0], c[1] + a * nrm[1], c[2] + a * nrm[2]};
        const ik::Vec3 w = flow.velocityAt(p);
        const double sp = std::sqrt(dot(w, w));
        EXPECT_NEAR(sp, 1.5 * U * std::sin(th), 1e-12 * U);  // surface speed 3/2 U sin(theta)
        EXPECT_NEAR(dot(w, nrm), 0.0, 1e-12 * U);            // tangential
        vmax = std::max(vmax, sp);
      }
    }
    EXPECT_NEAR(vmax, 1.5 * U, 1e-12 * U);
    // stagnation points
    for (double s : {-1.0, 1.0}) {
      const ik::Vec3 w = flow.velocityAt({c[0] + s * a * e[0], c[1] + s * a * e[1], c[2] + s * a * e[2]});
      EXPECT_NEAR(std::sqrt(dot(w, w)), 0.0, 1e-12 * U);
    }
    // far field, 1/r^3 decay
    for (double r : {1e2, 1e4}) {
      const ik::Vec3 w = flow.velocityAt({c[0] + r * a * t1[0], c[1] + r * a * t1[1], c[2] + r * a * t1[2]});
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(w[k], u[k], 1.01 * U / (r * r * r));
    }
  }
}

namespace {
/// A drag-only lump released upstream of a cylinder (radius a at the origin, air along +x).
Flight cylinderShot(double y0, double dt) {
  const double a = 0.5, U = 50.0;
  ik::CylinderFlow flow({U, 0, 0}, a, {0, 0, 0});
  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof3;
  cfg.aero = ik::AeroModel::SphereDrag;
  cfg.sphere_drag_coefficient = 0.5;
  cfg.air_density = 1.2;
  cfg.gravity = {0, 0, 0};
  cfg.dt = dt;
  cfg.t_max = 2.0;
  cfg.stop_plane = ik::StopPlane{{5 * a, 0, 0}, {1, 0, 0}};
  ik::FragmentState s;
  s.position = {-10 * a, y0, 0};
  s.velocity = {U, 0, 0};
  // 2 cm ice sphere: m = 917 * pi/6 d^3, S = pi/4 d^2 (Stokes number >> 1: it barely follows the air)
  const double d = 0.02;
  return fly(cfg, flow, s, lumpParams(917 * M_PI / 6 * d * d * d, M_PI / 4 * d * d));
}
}  // namespace

TEST(AnalyticFlow, StagnationLineFragmentStrikesCylinder) {
  const double a = 0.5;
  for (double dt : {1e-4, 1e-3}) {
    const Flight f = cylinderShot(0.0, dt);
    ASSERT_EQ(f.status, ik::Status::Impact) << dt;
    const auto& p = f.event.state.position;
    const double r = std::hypot(p[0], p[1]);
    std::printf("cylinder impact (dt %g): x %.9f y %.3g |r|/a - 1 = %.3g, t %.6f s\n", dt, p[0], p[1], r / a - 1, f.event.t);
    EXPECT_NEAR(r / a, 1.0, 1e-6) << dt;
    EXPECT_LT(p[0], 0.0);                  // on the upstream face
    EXPECT_NEAR(p[1], 0.0, 1e-12);         // the stagnation line is a symmetry line
    EXPECT_GT(f.event.state.velocity[0], 0.0);  // still moving toward the wall
    EXPECT_GT(f.event.t, f.t_end - dt - 1e-12);
    EXPECT_LE(f.event.t, f.t_end + 1e-12);
    EXPECT_EQ(f.event.flow_flag, ik::kFlowWall);
  }
  // Well off the stagnation line the fragment passes the cylinder and crosses the stop plane.
  const Flight miss = cylinderShot(1.5 * a, 1e-4);
  EXPECT_EQ(miss.status, ik::Status::Crossed);
  EXPECT_GT(miss.event.state.position[1], a);
  // Just inside the geometric shadow it still hits (heavy fragment), above the stagnation point.
  const Flight graze = cylinderShot(0.8 * a, 1e-4);
  ASSERT_EQ(graze.status, ik::Status::Impact);
  const auto& g = graze.event.state.position;
  EXPECT_NEAR(std::hypot(g[0], g[1]) / a, 1.0, 1e-6);
  EXPECT_GT(g[1], 0.0);
}

TEST(AnalyticFlow, OnImpactFalseFliesThroughWall) {
  // stop_on_impact = false: the wall does not end the lane (it flies on to the plane).
  const double a = 0.5, U = 50.0;
  ik::CylinderFlow flow({U, 0, 0}, a, {0, 0, 0});
  ik::IntegratorConfig cfg = vacuum(ik::Model::Dof3, 1e-4, 1.0, {0, 0, 0});
  cfg.stop_plane = ik::StopPlane{{5 * a, 0, 0}, {1, 0, 0}};
  cfg.stop_on_impact = false;
  ik::FragmentState s;
  s.position = {-10 * a, 0, 0};
  s.velocity = {U, 0, 0};
  const Flight f = fly(cfg, flow, s);
  EXPECT_EQ(f.status, ik::Status::Crossed);
  EXPECT_NEAR(f.event.t, 15 * a / U, 1e-12);
}

// ---- lane independence ----------------------------------------------------------------------

namespace {

ik::FragmentParams plate(double l, double t, double damp, double lf, double df) {
  ik::FragmentParams p;
  p.mass = 917.0 * l * l * t;
  const double ixx = p.mass / 12 * (l * l + t * t), izz = p.mass / 6 * l * l;
  p.inertia = {{{ixx, 0, 0}, {0, ixx, 0}, {0, 0, izz}}};
  p.area = l * l;
  p.chord = l;
  p.damping = {damp, damp, damp};
  p.lift_factor = lf;
  p.drag_factor = df;
  return p;
}

struct Lane {
  ik::FragmentState s;
  ik::FragmentParams p;
};

Lane randomLane(std::mt19937_64& rng, ik::Model m) {
  std::uniform_real_distribution<double> u(0, 1);
  Lane L;
  L.p = plate(0.06 + 0.1 * u(rng), 0.02 + 0.03 * u(rng), 0.0225 * u(rng), 0.9 + 0.2 * u(rng), 0.9 + 0.2 * u(rng));
  L.s.position = {-0.1 + 0.2 * u(rng), 0.1 + 0.1 * u(rng), m == ik::Model::Dof3 ? 0.0 : 0.05 * u(rng)};
  L.s.delta = 2 * M_PI * u(rng);
  L.s.delta_rate = 20 * (u(rng) - 0.5);
  L.s.q = ik::quatFromEuler(2 * M_PI * u(rng), 1.2 * (u(rng) - 0.5), 2 * M_PI * u(rng));
  L.s.body_rates = {10 * (u(rng) - 0.5), 10 * (u(rng) - 0.5), 10 * (u(rng) - 0.5)};
  return L;
}

/// The lane's state after every step while it runs, then its event: as flat doubles.
std::vector<double> record(const ik::Integrator& integ, ik::ParticleBatch& b, std::size_t lane) {
  std::vector<double> out;
  auto push = [&](const ik::FragmentState& s) {
    for (double x : s.position) out.push_back(x);
    for (double x : s.velocity) out.push_back(x);
    out.push_back(s.delta);
    out.push_back(s.delta_rate);
    for (double x : s.q) out.push_back(x);
    for (double x : s.body_rates) out.push_back(x);
  };
  bool done = false;
  integ.run(b, [&](ik::ParticleBatch& bb) {
    if (done) return;
    if (bb.status(lane) == ik::Status::Active) {
      push(bb.get(lane));
    } else {
      done = true;
      out.push_back(static_cast<double>(bb.status(lane)));
      out.push_back(bb.event(lane).t);
      push(bb.event(lane).state);
    }
  });
  return out;
}

}  // namespace

TEST(LaneIndependence, TrajectoryBitwiseSameInAnyBatchAndLane) {
  struct Setup {
    ik::Model model;
    ik::AeroModel aero;
    bool cylinder;
  };
  const Setup setups[] = {
      {ik::Model::Dof3, ik::AeroModel::FlatPlateEmpirical, false},
      {ik::Model::Dof4, ik::AeroModel::FlatPlateEmpirical, false},
      {ik::Model::Dof6, ik::AeroModel::FlatPlate6Dof, false},
      {ik::Model::Dof3, ik::AeroModel::FlatPlateEmpirical, true},  // a sampled (non-uniform) field
  };
  for (const Setup& su : setups) {
    ik::UniformFlow uni({113.18, 0, 0});
    ik::CylinderFlow cyl({113.18, 0, 0}, 0.5, {3.0, -0.6, 0});
    const ik::FlowField& flow = su.cylinder ? static_cast<const ik::FlowField&>(cyl) : uni;
    ik::IntegratorConfig cfg;
    cfg.model = su.model;
    cfg.aero = su.aero;
    cfg.air_density = 0.754;
    cfg.dt = 1e-4;
    cfg.t_max = 0.06;
    cfg.stop_plane = ik::StopPlane{{4.572, 0, 0}, {1, 0, 0}};
    ik::Integrator integ(cfg, flow);
    std::mt19937_64 rng(2024);
    const Lane me = randomLane(rng, su.model);

    ik::ParticleBatch b1(su.model, 1);
    b1.set(0, me.s, me.p);
    const std::vector<double> alone = record(integ, b1, 0);
    ASSERT_GT(alone.size(), 100u);

    struct Placement {
      std::size_t n, lane;
    };
    for (const Placement pl : {Placement{37, 5}, Placement{4096, 1000}}) {
      ik::ParticleBatch b(su.model, pl.n);
      std::mt19937_64 others(pl.n);
      for (std::size_t i = 0; i < pl.n; ++i) {
        const Lane L = randomLane(others, su.model);
        if (i == pl.lane) b.set(i, me.s, me.p);
        else b.set(i, L.s, L.p);
      }
      // Some neighbours end early (already past the plane after a step or two, or a short clock).
      for (std::size_t i = 0; i < pl.n; i += 7)
        if (i != pl.lane) {
          Lane L = randomLane(others, su.model);
          L.s.position[0] = 4.57;
          L.s.velocity = {100, 0, 0};
          b.set(i, L.s, L.p);
        }
      const std::vector<double> in_batch = record(integ, b, pl.lane);
      ASSERT_EQ(in_batch.size(), alone.size()) << toString(su.model) << " batch " << pl.n;
      std::size_t diff = 0;
      for (std::size_t k = 0; k < alone.size(); ++k)
        if (!(in_batch[k] == alone[k]) && !(std::isnan(in_batch[k]) && std::isnan(alone[k]))) ++diff;
      EXPECT_EQ(diff, 0u) << toString(su.model) << (su.cylinder ? " cylinder" : "") << " batch " << pl.n << " lane "
                          << pl.lane;
    }
  }
}

// ---- a locked aerodynamic piece where the air jumps ----------------------------------------

namespace {

/// A wall at y = 0: 65 m/s along +x above it, no air and kFlowWall below it (as a mesh gives
/// behind a wall face).
class WallBelowY0 : public ik::FlowField {
 public:
  void sample(const ik::FlowQuery& q) const override {
    for (std::size_t i = 0; i < q.n; ++i) {
      if (!q.active[i]) continue;
      const bool behind = q.y[i] <= 0.0;
      q.u[i] = behind ? 0.0 : 65.0;
      q.v[i] = 0.0;
      q.w[i] = 0.0;
      if (q.flag) q.flag[i] = behind ? ik::kFlowWall : ik::kFlowOk;
    }
  }
};

}  // namespace

TEST(Impact, ALockedLowPieceStaysBoundedWhenTheStagesFallBehindAWall) {
  // A 6-DOF plate lying on the wall (body z along +y), flying into it at 8 m/s. In the air its
  // relative velocity is nearly in its plane (alpha 7 deg, the low piece); a stage behind the
  // wall sees no air, so there the relative velocity is along the normal (alpha ~90 deg) with the
  // low piece still locked. Its formulas (CL = 1.31 tan alpha, CD ~ tan^2) must not be taken
  // there: unclamped they gave the plate 6e4 rad/s and sent it 0.3 m past the wall in one step
  // (cases/wing_iced_region.yaml, ~3 plates in 20,000), counted as crossed far off the plane.
  WallBelowY0 wall;
  ik::IntegratorConfig cfg;
  cfg.model = ik::Model::Dof6;
  cfg.aero = ik::AeroModel::FlatPlate6Dof;
  cfg.gravity = {0, 0, 0};
  cfg.dt = 5e-4;
  cfg.t_max = 1.0;
  ik::FragmentParams p;
  p.mass = 0.34;
  p.area = 0.37 * 0.156;
  p.chord = 0.156;
  p.inertia = {{{7e-4, 0, 0}, {0, 3.9e-3, 0}, {0, 0, 4.6e-3}}};
  p.damping = {0.033, 0.033, 0.033};
  ik::FragmentState s;
  s.position = {0, 1e-3, 0};  // 1 mm above the wall: the first step's later stages fall behind it
  s.velocity = {0.01, -8.0, 0};
  const double h = std::sqrt(0.5);
  s.q = {h, -h, 0, 0};  // -90 deg about x: body z on airplane +y
  // Without switch location the locked step is kept, as it is for a lane that switched within
  // the last few steps (the chatter rule), the path the wing's plates took.
  for (bool locate : {true, false}) {
    cfg.locate_switches = locate;
    const Flight f = fly(cfg, wall, s, p);
    ASSERT_EQ(f.status, ik::Status::Impact) << locate;
    const ik::FragmentState& e = f.event.state;
    EXPECT_NEAR(e.position[1], 0.0, 1e-6) << locate;  // struck at the wall
    EXPECT_LT(std::hypot(e.velocity[0], e.velocity[1], e.velocity[2]), 70.0) << locate;  // no faster than the air
    EXPECT_LT(std::hypot(e.body_rates[0], e.body_rates[1], e.body_rates[2]), 100.0) << locate;
  }
}

TEST(FlatPlate, TheLowPieceIsClampedFarPastItsSwitchOnly) {
  namespace fp = ik::flat_plate;
  // 3/4-DOF: the low piece's CL is 1.31 tan(alpha) up to 60 deg, then held.
  for (double deg : {10.0, 35.0, 50.0, 59.9}) {
    double cl, cd, cm;
    const double a = deg * M_PI / 180;
    fp::coefficients(fp::kLow, std::sin(a), std::cos(a), cl, cd, cm);
    EXPECT_NEAR(cl, fp::kClLow * std::tan(a), 1e-12 * (1 + cl)) << deg;
  }
  for (double deg : {60.1, 80.0, 89.999, 90.0}) {
    double cl, cd, cm;
    const double a = deg * M_PI / 180;
    fp::coefficients(fp::kLow, std::sin(a), std::cos(a), cl, cd, cm);
    EXPECT_NEAR(cl, fp::kClLow * fp::kTanLowLimit, 1e-12) << deg;
    EXPECT_TRUE(std::isfinite(cd) && cd < 3.5) << deg;  // 0.0125 + 0.664 (1.31 tan 60)^2 = 3.43
  }
  // 6-DOF: the same on the normal and in-plane components, broadside included.
  for (double vp : {1.0, 0.1, 1e-6}) {
    const double v[3] = {vp, 0, 1.0};
    double cf[3], cmv[3], cl, cd, cm;
    fp::coefficients6(0, v, cf, cmv, cl, cd, cm);
    EXPECT_NEAR(cl, fp::kClLow * std::min(1.0 / vp, fp::kTanLowLimit), 1e-12) << vp;
    for (double x : {cf[0], cf[1], cf[2], cmv[0], cmv[1], cmv[2]}) EXPECT_TRUE(std::isfinite(x) && std::fabs(x) < 5.0) << vp;
  }
}
