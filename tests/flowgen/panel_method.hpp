#pragma once
// An independent check for the potential solver's lift: the Hess-Smith panel method (constant
// source strength per panel plus one vortex strength shared by all panels; Hess & Smith 1967;
// Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., section 11.2; Moran, An Introduction to
// Theoretical and Computational Aerodynamics, ch. 4). Header-only: the test folder's CMake builds
// only *_test.cpp files.
//
// Unknowns: N source strengths sigma_j and the vortex strength gamma (counterclockwise positive).
// Equations: zero normal velocity at the N panel midpoints, and the Kutta condition: equal speeds
// leaving the trailing edge on the first and last panels (V . t_first + V . t_last = 0 for a
// contour ordered counterclockwise from the trailing edge).
#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <vector>

#include "flowgen/geometry.hpp"

namespace icetraj::flowgen::testing {

struct PanelSolution {
  double circulation = 0;  // clockwise positive (lift = rho U Gamma), m^2/s for unit speed
  double lift_coefficient = 0;
};

/**
 * Panels between consecutive contour points (closed: the last point joins the first), the contour
 * counterclockwise and starting at the trailing edge, as flowgen::Section orders it. Freestream of
 * unit speed at angle alpha (rad) to +x; `chord` for CL = 2 Gamma / (U c).
 */
inline PanelSolution hessSmith(const std::vector<Point2>& contour, double alpha, double chord) {
  const int n = static_cast<int>(contour.size());
  std::vector<double> x0(n), y0(n), len(n), tx(n), ty(n), cx(n), cy(n);
  for (int j = 0; j < n; ++j) {
    const Point2& a = contour[j];
    const Point2& b = contour[(j + 1) % n];
    x0[j] = a[0], y0[j] = a[1];
    len[j] = std::hypot(b[0] - a[0], b[1] - a[1]);
    tx[j] = (b[0] - a[0]) / len[j], ty[j] = (b[1] - a[1]) / len[j];
    cx[j] = 0.5 * (a[0] + b[0]), cy[j] = 0.5 * (a[1] + b[1]);
  }
  // Velocity at midpoint i induced by panel j with unit source (us, vs) and unit vortex (uv, vv)
  // density, global axes. Local frame of j: xi along t_j, eta = left normal (the body's inside for
  // a counterclockwise contour). Constant source: u_xi = ln(r1/r2) / 2 pi, u_eta = dtheta / 2 pi with
  // dtheta the signed angle the panel subtends; the vortex is the source rotated by +90 degrees.
  auto induced = [&](int i, int j, double& us, double& vs, double& uv, double& vv) {
    const double dx = cx[i] - x0[j], dy = cy[i] - y0[j];
    const double xi = dx * tx[j] + dy * ty[j], eta = -dx * ty[j] + dy * tx[j];
    double log_ratio, dtheta;
    if (i == j) {
      log_ratio = 0, dtheta = -std::numbers::pi;  // the outside (eta -> 0-) limit on the panel itself
    } else {
      const double r1 = std::hypot(xi, eta), r2 = std::hypot(xi - len[j], eta);
      log_ratio = std::log(r1 / r2);
      dtheta = std::atan2(len[j] * eta, xi * (xi - len[j]) + eta * eta);
    }
    const double s_xi = log_ratio / (2 * std::numbers::pi), s_eta = dtheta / (2 * std::numbers::pi);
    const double v_xi = -s_eta, v_eta = s_xi;
    us = s_xi * tx[j] - s_eta * ty[j], vs = s_xi * ty[j] + s_eta * tx[j];
    uv = v_xi * tx[j] - v_eta * ty[j], vv = v_xi * ty[j] + v_eta * tx[j];
  };
  const double U = std::cos(alpha), V = std::sin(alpha);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 1, n + 1);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  // Outward normal of a counterclockwise contour: the tangent turned by -90 degrees.
  for (int i = 0; i < n; ++i) {
    const double nx = ty[i], ny = -tx[i];
    for (int j = 0; j < n; ++j) {
      double us, vs, uv, vv;
      induced(i, j, us, vs, uv, vv);
      A(i, j) = us * nx + vs * ny;
      A(i, n) += uv * nx + vv * ny;
    }
    rhs(i) = -(U * nx + V * ny);
  }
  // Kutta: (V_first . t_first) + (V_last . t_last) = 0.
  for (int k : {0, n - 1}) {
    for (int j = 0; j < n; ++j) {
      double us, vs, uv, vv;
      induced(k, j, us, vs, uv, vv);
      A(n, j) += us * tx[k] + vs * ty[k];
      A(n, n) += uv * tx[k] + vv * ty[k];
    }
    rhs(n) -= U * tx[k] + V * ty[k];
  }
  const Eigen::VectorXd s = A.partialPivLu().solve(rhs);
  double perimeter = 0;
  for (double l : len) perimeter += l;
  PanelSolution out;
  out.circulation = -s(n) * perimeter;  // counterclockwise vortex sheet -> clockwise circulation
  out.lift_coefficient = 2 * out.circulation / chord;
  return out;
}

}  // namespace icetraj::flowgen::testing
