#include "kernel/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "kernel/detail/rhs.hpp"
#include "kernel/error.hpp"
#include "kernel/flat_plate.hpp"
#include "kernel/rotation.hpp"
#include "kernel/vec3.hpp"

namespace icetraj::kernel {

using detail::LaneParams;
using detail::RhsContext;

namespace {

// Lanes are stepped in tiles so that a tile's state, workspace and parameters stay in L1/L2
// whatever the batch size; one flowfield call per tile per stage.
constexpr std::size_t kTile = 128;
static_assert(kTile % kFlowCacheBlock == 0 && ParticleBatch::kLanes % kFlowCacheBlock == 0,
              "a tile's FlowQuery::cache starts at a block");
// Switches closer together than this many steps are treated as chattering (see stepImpl).
constexpr std::int64_t kChatterSteps = 4;

struct Ctx {
  RhsContext rhs;
  double h = 1e-4, t_max = 5;
  double rho = 1.225;
  Vec3 w{0, 0, 0};  // uniform air velocity
  const FlowField* flow = nullptr;
  bool uniform = true, density_field = false;
  bool has_plane = false;
  Vec3 pp{0, 0, 0}, pn{1, 0, 0};
  bool stop_on_impact = true, locate = true;
};

// ---- scalar helpers for the rare lanes that need attention -------------------------------

struct Air {
  double wx, wy, wz, rho;
  std::uint8_t flag;
};

Air airAt(const Ctx& C, const double* s, std::int32_t* cell) {
  if (C.uniform) return {C.w[0], C.w[1], C.w[2], C.rho, kFlowOk};
  const PointSample a = samplePoint(*C.flow, {s[col::kX], s[col::kY], s[col::kZ]}, cell);
  return {a.velocity[0], a.velocity[1], a.velocity[2], C.density_field ? a.rho : C.rho, a.flag};
}

template <class Rhs>
double evalScalar(const Ctx& C, const double* s, const LaneParams& p, double lock, double* k, std::int32_t* cell) {
  const Air a = airAt(C, s, cell);
  const double rho = C.density_field ? a.rho : (p.rho > 0.0 ? p.rho : C.rho);
  return Rhs::eval(C.rhs, s, a.wx, a.wy, a.wz, rho, p, lock, k);
}

/// One classical RK4 step of size h from s0; f(s, k) writes the derivative k at s.
template <int D, class F>
ICETRAJ_INLINE void rk4Step(F&& f, const double* s0, double h, double* out) {
  double k[D], s[D], acc[D];
  f(s0, k);
#pragma GCC unroll 16
  for (int c = 0; c < D; ++c) {
    acc[c] = s0[c] + h / 6 * k[c];
    s[c] = s0[c] + h / 2 * k[c];
  }
  f(s, k);
#pragma GCC unroll 16
  for (int c = 0; c < D; ++c) {
    acc[c] += h / 3 * k[c];
    s[c] = s0[c] + h / 2 * k[c];
  }
  f(s, k);
#pragma GCC unroll 16
  for (int c = 0; c < D; ++c) {
    acc[c] += h / 3 * k[c];
    s[c] = s0[c] + h * k[c];
  }
  f(s, k);
#pragma GCC unroll 16
  for (int c = 0; c < D; ++c) out[c] = acc[c] + h / 6 * k[c];
}

/// One scalar RK4 step of size h with the aerodynamic piece held at lock.
template <class Rhs>
void rk4Scalar(const Ctx& C, const double* s0, double h, const LaneParams& p, double lock, double* out,
               std::int32_t* cell) {
  rk4Step<Rhs::kDim>([&](const double* s, double* k) { evalScalar<Rhs>(C, s, p, lock, k, cell); }, s0, h, out);
}

/// The cubic Hermite basis at theta in [0, 1]: y(th) = h00 y0 + h10 h y0' + h01 y1 + h11 h y1'.
struct HermiteBasis {
  double h00, h10, h01, h11;
};
ICETRAJ_INLINE HermiteBasis hermiteBasis(double th) {
  const double t2 = th * th, t3 = t2 * th;
  return {2 * t3 - 3 * t2 + 1, t3 - 2 * t2 + th, -2 * t3 + 3 * t2, t3 - t2};
}

/// Cubic Hermite interpolant of a state over a step of size h, at theta in [0, 1].
template <int D>
void hermite(const double* y0, const double* f0, const double* y1, const double* f1, double h, double th, double* out) {
  const HermiteBasis w = hermiteBasis(th);
  for (int c = 0; c < D; ++c) out[c] = w.h00 * y0[c] + w.h10 * h * f0[c] + w.h01 * y1[c] + w.h11 * h * f1[c];
}

/// Root of g on [0, 1] with g(0) <= 0 < g(1), by the Illinois variant of regula falsi.
template <class G>
double illinois(G&& g, double g0, double g1) {
  double a = 0, b = 1, fa = g0, fb = g1;
  int side = 0;
  for (int it = 0; it < 80 && b - a > 1e-13; ++it) {
    double c = (fa * b - fb * a) / (fa - fb);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double fc = g(c);
    if (fc > 0) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return b;  // the first point past the switch (g > 0), so the new piece applies after it
}

template <class Rhs>
void loadLane(const double* base, std::size_t np, std::size_t i, double* s) {
  for (int c = 0; c < Rhs::kDim; ++c) s[c] = base[std::size_t(c) * np + i];
}
template <class Rhs>
void storeLane(double* base, std::size_t np, std::size_t i, const double* s) {
  for (int c = 0; c < Rhs::kDim; ++c) base[std::size_t(c) * np + i] = s[c];
}

/// Discontinuity locking: the vector pass integrated lane i with the piece of the step's start
/// held fixed. Where the state left that piece, find the switch on the Hermite interpolant,
/// integrate to it with the old piece and on from it with the new one (at most three switches).
template <class Rhs>
void relocateSwitch(const Ctx& C, const double* y0, const double* y1locked, double p0, const LaneParams& p,
                    double* out, std::int32_t* cell) {
  constexpr int D = Rhs::kDim;
  double ya[D], yb[D];
  std::copy(y0, y0 + D, ya);
  std::copy(y1locked, y1locked + D, yb);
  double piece = p0, remaining = C.h;
  for (int sw = 0; sw < 3; ++sw) {
    Air a0 = airAt(C, ya, cell), a1 = airAt(C, yb, cell);
    const double g0 = Rhs::exitValue(ya, a0.wx, a0.wy, a0.wz, piece);
    const double g1 = Rhs::exitValue(yb, a1.wx, a1.wy, a1.wz, piece);
    if (!(g1 > 0) || !(g0 <= 0)) break;  // grazing or no switch left: accept the locked step
    double f0[D], f1[D], yt[D];
    evalScalar<Rhs>(C, ya, p, piece, f0, cell);
    evalScalar<Rhs>(C, yb, p, piece, f1, cell);
    const double h = remaining;
    const double th = illinois(
        [&](double t) {
          hermite<D>(ya, f0, yb, f1, h, t, yt);
          const Air at = airAt(C, yt, cell);
          return Rhs::exitValue(yt, at.wx, at.wy, at.wz, piece);
        },
        g0, g1);
    const double next = Rhs::pieceAt(yb, a1.wx, a1.wy, a1.wz);
    double ymid[D];
    rk4Scalar<Rhs>(C, ya, th * h, p, piece, ymid, cell);
    remaining = (1 - th) * h;
    piece = next;
    std::copy(ymid, ymid + D, ya);
    rk4Scalar<Rhs>(C, ya, remaining, p, piece, yb, cell);
    const Air ae = airAt(C, yb, cell);
    if (Rhs::pieceAt(yb, ae.wx, ae.wy, ae.wz) == piece) break;
  }
  std::copy(yb, yb + D, out);
}

// ---- relocateSwitch for many lanes at once (uniform flowfields) --------------------------
// A tumbling plate crosses a piece every 15-20 steps, and lane by lane the relocation was 40%
// of a uniform 3-DOF campaign at dt 5e-4 s. Here every lane of the batch that switched in this
// step is gathered into compact columns and relocated in loops over lanes that vectorise like
// the stage loops: the same arithmetic as relocateSwitch() lane by lane (each lane keeps its own
// bracket, iteration count and switch count; a finished lane is held by selects), so a lane's
// result does not depend on which lanes it is relocated with.

/// RK4 in uniform flow, for the compact relocation loops.
template <class Rhs>
ICETRAJ_INLINE void rk4Uniform(const RhsContext& rc, double wx, double wy, double wz, const double* s0, double h,
                               const LaneParams& p, double rho, double lock, double* out) {
  rk4Step<Rhs::kDim>([&](const double* s, double* k) ICETRAJ_LAMBDA_INLINE { Rhs::eval(rc, s, wx, wy, wz, rho, p, lock, k); }, s0, h, out);
}

/// Lane l of the D columns x (column stride R) into s.
template <int D>
ICETRAJ_INLINE void loadColumns(const double* x, std::size_t R, std::size_t l, double* s) {
#pragma GCC unroll 16
  for (int c = 0; c < D; ++c) s[c] = x[std::size_t(c) * R + l];
}

/// Relocates the switches of lanes[0, count) (uniform flow): y0 the step's start, y the locked
/// step's end, replaced by the relocated end. ws: ParticleBatch::kRelocColumns * np doubles.
template <class Rhs>
void relocateUniformLanes(const Ctx& C, const double* y0, double* y, const double* prm, std::size_t np,
                          const double* piece0, const std::uint32_t* lanes, std::size_t count, double* ws) {
  constexpr int D = Rhs::kDim;
  const std::size_t R = (count + ParticleBatch::kLanes - 1) / ParticleBatch::kLanes * ParticleBatch::kLanes;
  // The workspace's columns, each R long: 4 D state and derivative columns, the parameters and
  // 12 per-lane scalars.
  static_assert(4 * D + par::kCount + 12 <= ParticleBatch::kRelocColumns, "ParticleBatch::reloc_ws_ is too small");
  double* w = ws;
  auto take = [&](std::size_t n) {
    double* p = w;
    w += n * R;
    return p;
  };
  double* __restrict ya = take(D);
  double* __restrict yb = take(D);
  double* __restrict f0 = take(D);
  double* __restrict f1 = take(D);
  double* __restrict pr = take(par::kCount);
  double* __restrict piece = take(1);
  double* __restrict rem = take(1);
  double* __restrict live = take(1);
  double* __restrict g0 = take(1);
  double* __restrict g1 = take(1);
  double* __restrict A = take(1);
  double* __restrict B = take(1);
  double* __restrict FA = take(1);
  double* __restrict FB = take(1);
  double* __restrict side = take(1);
  double* __restrict run = take(1);
  double* __restrict rho = take(1);
  for (std::size_t l = 0; l < R; ++l) {  // padding lanes repeat the last lane
    const std::size_t i = lanes[l < count ? l : count - 1];
    for (int c = 0; c < D; ++c) {
      ya[std::size_t(c) * R + l] = y0[std::size_t(c) * np + i];
      yb[std::size_t(c) * R + l] = y[std::size_t(c) * np + i];
    }
    for (int q = 0; q < par::kCount; ++q) pr[std::size_t(q) * R + l] = prm[std::size_t(q) * np + i];
    const double lr = prm[std::size_t(par::kAirDensity) * np + i];
    rho[l] = lr > 0.0 ? lr : C.rho;
    piece[l] = piece0[i];
    rem[l] = C.h;
    live[l] = 1.0;
  }
  const RhsContext rc = C.rhs;
  const double wx = C.w[0], wy = C.w[1], wz = C.w[2];
  auto any = [&](const double* m) {
    for (std::size_t l = 0; l < R; ++l)
      if (m[l] != 0.0) return true;
    return false;
  };
  for (int sw = 0; sw < 3; ++sw) {
#pragma GCC ivdep
    for (std::size_t l = 0; l < R; ++l) {
      double sa[D], sb[D];
      loadColumns<D>(ya, R, l, sa);
      loadColumns<D>(yb, R, l, sb);
      const double e0 = Rhs::exitValue(sa, wx, wy, wz, piece[l]);
      const double e1 = Rhs::exitValue(sb, wx, wy, wz, piece[l]);
      g0[l] = e0;
      g1[l] = e1;
      // grazing or no switch left: the lane keeps its step (relocateSwitch's break)
      live[l] = (live[l] != 0.0) & (e1 > 0) & (e0 <= 0) ? 1.0 : 0.0;
    }
    if (!any(live)) break;
#pragma GCC ivdep
    for (std::size_t l = 0; l < R; ++l) {
      double sa[D], sb[D], ka[D], kb[D];
      loadColumns<D>(ya, R, l, sa);
      loadColumns<D>(yb, R, l, sb);
      const LaneParams p = detail::loadParams(pr, R, l);
      Rhs::eval(rc, sa, wx, wy, wz, rho[l], p, piece[l], ka);
      Rhs::eval(rc, sb, wx, wy, wz, rho[l], p, piece[l], kb);
#pragma GCC unroll 16
      for (int c = 0; c < D; ++c) f0[std::size_t(c) * R + l] = ka[c], f1[std::size_t(c) * R + l] = kb[c];
      A[l] = 0, B[l] = 1, FA[l] = g0[l], FB[l] = g1[l], side[l] = 0;  // illinois() from its start
      run[l] = live[l];
    }
    for (int it = 0; it < 80; ++it) {
#pragma GCC ivdep
      for (std::size_t l = 0; l < R; ++l) {
        const double a = A[l], b = B[l], fa = FA[l], fb = FB[l], sd = side[l];
        const bool r = (run[l] != 0.0) & (b - a > 1e-13);
        const double c0 = (fa * b - fb * a) / (fa - fb);
        const double c = (c0 > a) & (c0 < b) ? c0 : 0.5 * (a + b);
        const double h = rem[l];
        const HermiteBasis hb = hermiteBasis(c);  // hermite(), on the columns
        double yt[D];
#pragma GCC unroll 16
        for (int q = 0; q < D; ++q) {
          const std::size_t j = std::size_t(q) * R + l;
          yt[q] = hb.h00 * ya[j] + hb.h10 * h * f0[j] + hb.h01 * yb[j] + hb.h11 * h * f1[j];
        }
        const double fc = Rhs::exitValue(yt, wx, wy, wz, piece[l]);
        const bool pos = fc > 0;
        A[l] = r & !pos ? c : a;
        B[l] = r & pos ? c : b;
        FA[l] = r ? (pos ? (sd == -1.0 ? fa * 0.5 : fa) : fc) : fa;
        FB[l] = r ? (pos ? fc : (sd == 1.0 ? fb * 0.5 : fb)) : fb;
        side[l] = r ? (pos ? -1.0 : 1.0) : sd;
        run[l] = r ? 1.0 : 0.0;
      }
      if (!any(run)) break;
    }
#pragma GCC ivdep
    for (std::size_t l = 0; l < R; ++l) {
      double sa[D], sb[D], mid[D], end[D];
      loadColumns<D>(ya, R, l, sa);
      loadColumns<D>(yb, R, l, sb);
      const LaneParams p = detail::loadParams(pr, R, l);
      const double th = B[l];  // the first point past the switch, as illinois() returns
      const double next = Rhs::pieceAt(sb, wx, wy, wz);
      rk4Uniform<Rhs>(rc, wx, wy, wz, sa, th * rem[l], p, rho[l], piece[l], mid);
      const double r2 = (1 - th) * rem[l];
      rk4Uniform<Rhs>(rc, wx, wy, wz, mid, r2, p, rho[l], next, end);
      const bool go = live[l] != 0.0;
#pragma GCC unroll 16
      for (int c = 0; c < D; ++c) {
        const std::size_t j = std::size_t(c) * R + l;
        ya[j] = go ? mid[c] : ya[j];
        yb[j] = go ? end[c] : yb[j];
      }
      rem[l] = go ? r2 : rem[l];
      piece[l] = go ? next : piece[l];
      live[l] = go & (Rhs::pieceAt(end, wx, wy, wz) != next) ? 1.0 : 0.0;
    }
  }
  for (std::size_t l = 0; l < count; ++l) {
    const std::size_t i = lanes[l];
    for (int c = 0; c < D; ++c) y[std::size_t(c) * np + i] = yb[std::size_t(c) * R + l];
  }
}

template <class Rhs>
FragmentState toFragmentState(const double* s) {
  FragmentState f;
  for (int k = 0; k < 3; ++k) {
    f.position[k] = s[col::kX + k];
    f.velocity[k] = s[col::kU + k];
  }
  if constexpr (Rhs::kDim == 13) {
    for (int k = 0; k < 4; ++k) f.q[k] = s[col::kQ1 + k];
    for (int k = 0; k < 3; ++k) f.body_rates[k] = s[col::kP + k];
  } else {
    f.delta = s[col::kDelta];
    f.delta_rate = s[col::kDeltaRate];
  }
  return f;
}

/// State at theta of the step: position and velocity on the Hermite interpolant (positions'
/// derivatives are the velocity states), orientation and rates linear (quaternion renormalised).
template <class Rhs>
FragmentState stateAt(const double* y0, const double* y1, double h, double th) {
  constexpr int D = Rhs::kDim;
  double s[D];
  const double t2 = th * th;
  const auto [h00, h10, h01, h11] = hermiteBasis(th);
  const double d00 = 6 * t2 - 6 * th, d10 = 3 * t2 - 4 * th + 1, d01 = -6 * t2 + 6 * th, d11 = 3 * t2 - 2 * th;
  for (int k = 0; k < 3; ++k) {
    const double p0 = y0[col::kX + k], p1 = y1[col::kX + k], v0 = y0[col::kU + k], v1 = y1[col::kU + k];
    s[col::kX + k] = h00 * p0 + h10 * h * v0 + h01 * p1 + h11 * h * v1;
    s[col::kU + k] = (d00 * p0 + d10 * h * v0 + d01 * p1 + d11 * h * v1) / h;
  }
  for (int c = col::kDelta; c < D; ++c) s[c] = (1 - th) * y0[c] + th * y1[c];
  if constexpr (D == 13) {
    double n = 0;
    for (int k = 0; k < 4; ++k) n += s[col::kQ1 + k] * s[col::kQ1 + k];
    n = std::sqrt(n);
    for (int k = 0; k < 4; ++k) s[col::kQ1 + k] /= n;
  } else {
    // delta on its own Hermite interpolant (its derivative is the rate state)
    s[col::kDelta] = h00 * y0[col::kDelta] + h10 * h * y0[col::kDeltaRate] + h01 * y1[col::kDelta] +
                     h11 * h * y1[col::kDeltaRate];
  }
  return toFragmentState<Rhs>(s);
}

double planeDistance(const Ctx& C, const double* s) {
  return C.pn[0] * (s[col::kX] - C.pp[0]) + C.pn[1] * (s[col::kY] - C.pp[1]) + C.pn[2] * (s[col::kZ] - C.pp[2]);
}

/// The lane-by-lane work after the vectorised step, for lanes flagged for attention.
template <class Rhs>
void attend(const Ctx& C, ParticleBatch& b, std::size_t i, double* y, const double* y0, const double* prm,
            std::size_t np, const double* piece0, const double* switched, double* last_switch, const double* side,
            std::int64_t step_no, const double* t, std::int32_t* cell, Status* status, LaneEvent* events) {
  constexpr int D = Rhs::kDim;
  double s0[D], s1[D];
  loadLane<Rhs>(y0, np, i, s0);
  loadLane<Rhs>(y, np, i, s1);
  const LaneParams p = detail::loadParams(prm, np, i);
  if constexpr (Rhs::kPieces) {
    if (switched[i] != 0.0 && C.locate) {  // (chattering lanes were cleared by the caller)
      relocateSwitch<Rhs>(C, s0, s1, piece0[i], p, s1, cell + i);
      storeLane<Rhs>(y, np, i, s1);
      last_switch[i] = static_cast<double>(step_no);
    }
  }
  const double t0 = t[i] - C.h;
  bool finite = true;
  for (int c = 0; c < D; ++c) finite = finite && std::isfinite(s1[c]);
  if (!finite) {
    status[i] = Status::Failed;
    events[i].t = t0;
    events[i].state = toFragmentState<Rhs>(s0);
    events[i].flow_flag = kFlowFailed;
    for (int c = 0; c < D; ++c) y[std::size_t(c) * np + i] = s0[c];
    return;
  }
  // Candidate events inside this step, by theta; the earliest wins.
  double best = 2.0;
  Status what = Status::Active;
  std::uint8_t flag_at = kFlowOk;
  if (!C.uniform) {
    const Air a1 = airAt(C, s1, cell + i);
    const bool wall = a1.flag == kFlowWall && C.stop_on_impact;
    const bool bad = a1.flag == kFlowOutside || a1.flag == kFlowFailed;
    if (wall || bad) {
      // Bisection on the Hermite path for the first flagged point.
      double lo = 0, hi = 1;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        const FragmentState f = stateAt<Rhs>(s0, s1, C.h, mid);
        double sm[D];
        std::copy(s1, s1 + D, sm);
        for (int k = 0; k < 3; ++k) sm[col::kX + k] = f.position[k];
        const Air am = airAt(C, sm, cell + i);
        const bool hit = (am.flag == kFlowWall && C.stop_on_impact) || am.flag == kFlowOutside || am.flag == kFlowFailed;
        (hit ? hi : lo) = mid;
      }
      best = hi;
      flag_at = a1.flag;
      what = a1.flag == kFlowWall ? Status::Impact : (a1.flag == kFlowOutside ? Status::LeftDomain : Status::Failed);
    }
  }
  if (C.has_plane) {
    const double d0 = planeDistance(C, s0) * side[i], d1 = planeDistance(C, s1) * side[i];
    if (d1 <= 0 && d0 > 0) {
      // -side n.(P(theta) - p) on the position Hermite cubic: <= 0 before the plane, > 0 past it.
      auto g = [&](double th) {
        const FragmentState f = stateAt<Rhs>(s0, s1, C.h, th);
        double sp[col::kCount] = {};
        for (int k = 0; k < 3; ++k) sp[col::kX + k] = f.position[k];
        return -side[i] * planeDistance(C, sp);
      };
      const double th = illinois(g, -d0, d1 == 0 ? 1e-300 : -d1);
      if (th < best) {
        best = th;
        what = Status::Crossed;
        flag_at = kFlowOk;
      }
    }
  }
  if (what == Status::Active && t[i] >= C.t_max - 1e-9 * C.h) {
    best = 1.0;
    what = Status::Timeout;
  }
  if (what != Status::Active) {
    status[i] = what;
    events[i].t = t0 + best * C.h;
    events[i].state = best >= 1.0 ? toFragmentState<Rhs>(s1) : stateAt<Rhs>(s0, s1, C.h, best);
    events[i].flow_flag = flag_at;
  }
  (void)b;
}

template <class Rhs, bool kUniform, int S>
inline void stageLoop(const Ctx& C, std::size_t i0, std::size_t i1, std::size_t np, double* __restrict y,
                      const double* __restrict y0, double* __restrict ys, double* __restrict acc,
                      const double* __restrict prm, const double* __restrict air, const double* __restrict rhoa,
                      double* __restrict piece0, double* __restrict switched) {
  constexpr int D = Rhs::kDim;
  const double h = C.h;
  const double* __restrict in = S == 0 ? y0 : ys;
  // Hoisted: a load from C inside the ternary below is conditional, which GCC's if-conversion
  // refuses ("control flow in loop"), and the uniform loops then stayed scalar.
  const double uwx = C.w[0], uwy = C.w[1], uwz = C.w[2], urho = C.rho;
#pragma GCC ivdep
  for (std::size_t i = i0; i < i1; ++i) {
    double s[D], k[D];
#pragma GCC unroll 16
    for (int c = 0; c < D; ++c) s[c] = in[std::size_t(c) * np + i];
    double wx, wy, wz, rho;
    const LaneParams p = detail::loadParams(prm, np, i);
    if constexpr (kUniform) {
      wx = uwx;
      wy = uwy;
      wz = uwz;
      rho = p.rho > 0.0 ? p.rho : urho;
    } else {
      wx = air[i];
      wy = air[np + i];
      wz = air[2 * np + i];
      rho = rhoa[i];
    }
    const double lock = S == 0 ? -1.0 : piece0[i];
    const double pa = Rhs::eval(C.rhs, s, wx, wy, wz, rho, p, lock, k);
    if constexpr (S == 0) {
      piece0[i] = pa;
    } else if constexpr (Rhs::kPieces) {
      switched[i] = pa != lock ? 1.0 : switched[i];
    }
#pragma GCC unroll 16
    for (int c = 0; c < D; ++c) {
      const std::size_t j = std::size_t(c) * np + i;
      const double base = y0[j];
      if constexpr (S == 0) {
        acc[j] = base + (h / 6) * k[c];
        ys[j] = base + (h / 2) * k[c];
      } else if constexpr (S == 1) {
        acc[j] += (h / 3) * k[c];
        ys[j] = base + (h / 2) * k[c];
      } else if constexpr (S == 2) {
        acc[j] += (h / 3) * k[c];
        ys[j] = base + h * k[c];
      } else {
        // Unconditional: a masked store is slow (vmaskmovpd); inactive lanes are restored
        // from y0 after the stage loops.
        y[j] = acc[j] + (h / 6) * k[c];
      }
    }
  }
}

}  // namespace

// ---- the instantiated kernels --------------------------------------------------------------

struct Integrator::Impl {
  Ctx C;
  void (*step)(const Ctx&, ParticleBatch&) = nullptr;

  template <class Rhs, bool kUniform>
  static void sampleTile(const Ctx& C, ParticleBatch& b, std::size_t i0, std::size_t i1, const double* pos) {
    const std::size_t np = b.np_;
    FlowQuery q;
    q.n = i1 - i0;
    q.x = pos + i0;
    q.y = pos + np + i0;
    q.z = pos + 2 * np + i0;
    q.active = b.active8_.data() + i0;
    q.u = b.air_.data() + i0;
    q.v = b.air_.data() + np + i0;
    q.w = b.air_.data() + 2 * np + i0;
    q.rho = b.rho_.data() + i0;
    q.cell = b.cell_stage_.data() + i0;
    for (int a = 0; a < 3; ++a) q.xi[a] = b.xi_stage_.data() + std::size_t(a) * np + i0;
    q.flag = b.flow_flag_.data() + i0;
    if (!b.flow_cache_.empty()) q.cache = b.flow_cache_.data() + i0 * C.flow->laneCacheColumns();  // (i0: whole tiles)
    C.flow->sample(q);
    // (restrict pointers and no branch inside: both loops vectorise; through the vectors' operator[]
    // they stayed scalar, 18 instructions per lane and stage)
    if (!C.density_field) {
      const double* __restrict lane_rho = b.params_.data() + std::size_t(par::kAirDensity) * np;
      double* __restrict rho = b.rho_.data();
      const double case_rho = C.rho;
      for (std::size_t i = i0; i < i1; ++i) rho[i] = lane_rho[i] > 0.0 ? lane_rho[i] : case_rho;
    }
    std::uint8_t* __restrict stage_flag = b.stage_flag_.data();
    const std::uint8_t* __restrict flow_flag = b.flow_flag_.data();
    for (std::size_t i = i0; i < i1; ++i) stage_flag[i] = std::max(stage_flag[i], flow_flag[i]);
  }

  template <class Rhs, bool kUniform>
  static void stepImpl(const Ctx& C, ParticleBatch& b) {
    constexpr int D = Rhs::kDim;
    const std::size_t np = b.np_, n = b.n_;
    double* y = b.state_.data();
    double* y0 = b.y0_.data();
    double* ys = b.ys_.data();
    double* acc = b.acc_.data();
    const double* prm = b.params_.data();
    double* act = b.active_.data();
    // Only the prefix up to the last active lane is stepped (drivers keep active lanes in front).
    std::size_t hi = 0;
    for (std::size_t i = n; i-- > 0;)
      if (b.status_[i] == Status::Active) {
        hi = i + 1;
        break;
      }
    hi = (hi + ParticleBatch::kLanes - 1) / ParticleBatch::kLanes * ParticleBatch::kLanes;
    for (std::size_t i = 0; i < hi; ++i) {
      const bool a = i < n && b.status_[i] == Status::Active;
      act[i] = a ? 1.0 : 0.0;
      b.active8_[i] = a;
      b.switched_[i] = 0.0;
      b.stage_flag_[i] = kFlowOk;
      if (a && b.side_[i] == 0.0) {  // first step of this lane: which side of the stop plane it starts on
        double s[D];
        loadLane<Rhs>(y, np, i, s);
        b.side_[i] = C.has_plane && planeDistance(C, s) > 0 ? 1.0 : -1.0;
        // side_ is the sign of n.(x - p) at release; a crossing makes it change sign.
      }
    }
    for (int c = 0; c < D; ++c) std::memcpy(y0 + std::size_t(c) * np, y + std::size_t(c) * np, sizeof(double) * hi);
    if (!kUniform) {
      if (b.flow_cache_owner_ != C.flow->id()) {
        // (allocates once per batch and field, at the first step, not in the steps after it)
        b.flow_cache_.assign(C.flow->laneCacheColumns() * np, 0.0);  // (np: whole blocks)
        b.flow_cache_owner_ = C.flow->id();
      }
      std::copy(b.cell_.begin(), b.cell_.begin() + hi, b.cell_stage_.begin());
      for (int a = 0; a < 3; ++a)
        std::memcpy(b.xi_stage_.data() + std::size_t(a) * np, b.xi_.data() + std::size_t(a) * np, sizeof(double) * hi);
    }
    for (std::size_t t0 = 0; t0 < hi; t0 += kTile) {
      const std::size_t t1 = std::min(hi, t0 + kTile);
      if (!kUniform) sampleTile<Rhs, kUniform>(C, b, t0, t1, y0);
      stageLoop<Rhs, kUniform, 0>(C, t0, t1, np, y, y0, ys, acc, prm, b.air_.data(), b.rho_.data(),
                                  b.piece0_.data(), b.switched_.data());
      if (!kUniform) sampleTile<Rhs, kUniform>(C, b, t0, t1, ys);
      stageLoop<Rhs, kUniform, 1>(C, t0, t1, np, y, y0, ys, acc, prm, b.air_.data(), b.rho_.data(),
                                  b.piece0_.data(), b.switched_.data());
      if (!kUniform) sampleTile<Rhs, kUniform>(C, b, t0, t1, ys);
      stageLoop<Rhs, kUniform, 2>(C, t0, t1, np, y, y0, ys, acc, prm, b.air_.data(), b.rho_.data(),
                                  b.piece0_.data(), b.switched_.data());
      if (!kUniform) sampleTile<Rhs, kUniform>(C, b, t0, t1, ys);
      stageLoop<Rhs, kUniform, 3>(C, t0, t1, np, y, y0, ys, acc, prm, b.air_.data(), b.rho_.data(),
                                  b.piece0_.data(), b.switched_.data());
    }
    for (std::size_t i = 0; i < hi; ++i)
      if (act[i] == 0.0)
        for (int c = 0; c < D; ++c) y[std::size_t(c) * np + i] = y0[std::size_t(c) * np + i];
    if (!kUniform) {
      // The first stage's cell is the hint for the next step's walk (the mesh issue uses it).
      for (std::size_t i = 0; i < hi; ++i)
        if (act[i] != 0.0) {
          b.cell_[i] = b.cell_stage_[i];
          for (int a = 0; a < 3; ++a) b.xi_[std::size_t(a) * np + i] = b.xi_stage_[std::size_t(a) * np + i];
        }
    }
    ++b.steps_;
    // Cheap screening in one vectorised pass; the rare lanes that need more go to attend().
    // (Done lane by lane with branches, this pass cost a quarter of a uniform 3-DOF step.)
    double* t = b.t_.data();
    double* need = b.need_.data();
    const std::size_t m = std::min(n, hi);
    {
      const double h = C.h, t_end = C.t_max - 1e-9 * C.h;
      const bool plane = C.has_plane;
      const double px = C.pp[0], py = C.pp[1], pz = C.pp[2], nx = C.pn[0], ny = C.pn[1], nz = C.pn[2];
      const double* __restrict sw = b.switched_.data();
      const double* __restrict sd = b.side_.data();
      const std::uint8_t* __restrict sf = b.stage_flag_.data();
      const double* __restrict a = act;
      double* __restrict tt = t;
      double* __restrict nd = need;
#pragma GCC ivdep
      for (std::size_t i = 0; i < m; ++i) {
        tt[i] += h * a[i];  // + 0 leaves an inactive lane's time as it is, bit for bit
        double sum = 0;
#pragma GCC unroll 16
        for (int c = 0; c < D; ++c) sum += y[std::size_t(c) * np + i];
        const double dist = nx * (y[std::size_t(col::kX) * np + i] - px) + ny * (y[std::size_t(col::kY) * np + i] - py) +
                            nz * (y[std::size_t(col::kZ) * np + i] - pz);
        // Bitwise, not short-circuit: branches would keep the loop scalar. need: 2 for an event
        // to check (time, flow flag, non-finite, plane), 1 for a switch only, 0 for nothing.
        const bool event = (tt[i] >= t_end) | (sf[i] != kFlowOk) | !(sum - sum == 0.0) | (plane & (dist * sd[i] <= 0.0));
        nd[i] = a[i] == 0.0 ? 0.0 : event ? 2.0 : sw[i] != 0.0 ? 1.0 : 0.0;
      }
    }
    // Uniform flow: the lanes that switched in this step are relocated together first (see
    // relocateUniformLanes); attend() then sees them done and checks the events on the new step.
    const bool together = Rhs::kPieces && C.uniform && !C.density_field && C.locate;
    std::size_t n_reloc = 0;
    std::uint32_t* reloc = b.reloc_.data();
    for (std::size_t i = 0; i < m; ++i) {
      if (need[i] == 0.0) continue;
      if constexpr (Rhs::kPieces) {
        // A lane that switched within the last few steps too is chattering about an attracting
        // jump (the broadside Cm step at 90 deg, thesis 6.1.1.2): keep the locked step, the
        // first-order sliding approximation; locating every crossing there would buy nothing
        // and cost a lot. A tumbling plate needs more than kChatterSteps to cross a piece.
        if (b.switched_[i] != 0.0 &&
            (!C.locate || b.last_switch_[i] >= static_cast<double>(b.steps_ - 1 - kChatterSteps))) {
          b.switched_[i] = 0.0;
          b.last_switch_[i] = static_cast<double>(b.steps_ - 1);
          if (need[i] < 2.0) continue;  // nothing else to check
        }
        if (together && b.switched_[i] != 0.0) {
          reloc[n_reloc++] = static_cast<std::uint32_t>(i);
          continue;
        }
      }
      attend<Rhs>(C, b, i, y, y0, prm, np, b.piece0_.data(), b.switched_.data(), b.last_switch_.data(),
                  b.side_.data(), b.steps_ - 1, t, b.cell_.data(), b.status_.data(), b.events_.data());
    }
    if constexpr (Rhs::kPieces) {
      if (n_reloc > 0) {
        relocateUniformLanes<Rhs>(C, y0, y, prm, np, b.piece0_.data(), reloc, n_reloc, b.reloc_ws_.data());
        for (std::size_t r = 0; r < n_reloc; ++r) {
          const std::size_t i = reloc[r];
          b.switched_[i] = 0.0;  // done: attend() only checks the events
          b.last_switch_[i] = static_cast<double>(b.steps_ - 1);
          attend<Rhs>(C, b, i, y, y0, prm, np, b.piece0_.data(), b.switched_.data(), b.last_switch_.data(),
                      b.side_.data(), b.steps_ - 1, t, b.cell_.data(), b.status_.data(), b.events_.data());
        }
      }
    }
  }

  template <class Rhs>
  void choose() {
    step = C.uniform ? &stepImpl<Rhs, true> : &stepImpl<Rhs, false>;
  }
};

Integrator::Integrator(const IntegratorConfig& cfg, const FlowField& flow)
    : cfg_(cfg), flow_(flow), impl_(std::make_unique<Impl>()) {
  if (!(cfg.dt > 0) || !std::isfinite(cfg.dt)) throw InputError("integration.dt must be > 0");
  if (!(cfg.t_max > 0) || !std::isfinite(cfg.t_max)) throw InputError("integration.t_max must be > 0");
  Ctx& C = impl_->C;
  C.rhs.gx = cfg.gravity[0];
  C.rhs.gy = cfg.gravity[1];
  C.rhs.gz = cfg.gravity[2];
  C.rhs.cd0 = cfg.side_force_coefficient;
  C.rhs.sphere_cd = cfg.sphere_drag_coefficient;
  C.rhs.quat_gain = cfg.quaternion_gain;
  C.rhs.table = cfg.table;
  C.rhs.table6 = cfg.table6;
  C.h = cfg.dt;
  C.t_max = cfg.t_max;
  C.rho = cfg.air_density;
  C.flow = &flow;
  C.uniform = flow.isUniform();
  C.w = flow.uniformVelocity();
  C.density_field = flow.hasDensity();
  C.has_plane = cfg.stop_plane.has_value();
  if (C.has_plane) {
    C.pp = cfg.stop_plane->point;
    C.pn = cfg.stop_plane->normal;
    const double nn = norm(C.pn);
    if (!(nn > 0)) throw InputError("stop.plane: the normal has zero length");
    for (double& x : C.pn) x /= nn;
  }
  C.stop_on_impact = cfg.stop_on_impact;
  C.locate = cfg.locate_switches;
  using namespace detail;
  const bool three = cfg.model == Model::Dof3;
  auto need = [](const void* t, const char* what) {
    if (!t) throw InputError(std::string("aero.model: ") + what + " needs aero.table");
  };
  if (cfg.model == Model::Dof6) {
    switch (cfg.aero) {
      case AeroModel::FlatPlate6Dof: impl_->choose<Rhs6<Aero6FlatPlate>>(); break;
      case AeroModel::Table6: need(cfg.table6, "table6"); impl_->choose<Rhs6<Aero6Table>>(); break;
      case AeroModel::SphereDrag: impl_->choose<Rhs6<Aero6Sphere>>(); break;
      case AeroModel::None: impl_->choose<Rhs6<Aero6None>>(); break;
      default: throw InputError("aero.model: " + std::string(toString(cfg.aero)) + " is not a 6-DOF model (use flat_plate_6dof, table6, sphere_drag or none)");
    }
  } else {
    auto pick = [&](auto three_tag, auto four_tag) {
      if (three) impl_->choose<decltype(three_tag)>();
      else impl_->choose<decltype(four_tag)>();
    };
    switch (cfg.aero) {
      case AeroModel::FlatPlateEmpirical: pick(Rhs34<Aero34FlatPlate, false>{}, Rhs34<Aero34FlatPlate, true>{}); break;
      case AeroModel::Table: need(cfg.table, "table"); pick(Rhs34<Aero34Table, false>{}, Rhs34<Aero34Table, true>{}); break;
      case AeroModel::SphereDrag: pick(Rhs34<Aero34Sphere, false>{}, Rhs34<Aero34Sphere, true>{}); break;
      case AeroModel::None: pick(Rhs34<Aero34None, false>{}, Rhs34<Aero34None, true>{}); break;
      default: throw InputError("aero.model: " + std::string(toString(cfg.aero)) + " is not a 3/4-DOF model (use flat_plate_empirical, table, sphere_drag or none)");
    }
  }
}

Integrator::~Integrator() = default;

void Integrator::step(ParticleBatch& batch) const {
  if (batch.model() != cfg_.model) throw Error("Integrator::step: batch model differs from the integrator's");
  impl_->step(impl_->C, batch);
}

namespace {
/// How many lanes are active, and how many of those are due (t + h <= limit): one pass that
/// vectorises (a host may advance 4096 lanes by one step of dt per call, and this pass runs before
/// every step: it must cost little beside it, as Integrator::run's activeCount does).
struct DueCount {
  std::int64_t active = 0, due = 0;
};
DueCount countDue(std::size_t n, const Status* status, const double* t, double h, double limit) {
  std::int64_t active = 0, due = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool a = status[i] == Status::Active;
    active += a;
    due += a & (t[i] + h <= limit);
  }
  return {active, due};
}
}  // namespace

std::int64_t Integrator::advance(ParticleBatch& b, double t_end) const {
  if (b.model() != cfg_.model) throw Error("Integrator::advance: batch model differs from the integrator's");
  if (std::isnan(t_end)) throw InputError("t_end is NaN");
  const double h = cfg_.dt, limit = t_end + 1e-6 * h;
  std::int64_t steps = 0;
  std::vector<std::uint32_t> waiting;  // (only when lanes of different times are not all due)
  for (;;) {
    const DueCount due = countDue(b.n_, b.status_.data(), b.t_.data(), h, limit);
    if (due.due == 0) return steps;
    if (due.due == due.active) {  // every active lane steps (lanes of one time: the usual case)
      step(b);
      ++steps;
      continue;
    }
    // Some active lanes are ahead: they wait one step as if inactive (status Timeout meanwhile;
    // step() leaves an inactive lane's state, time and cell as they are, bit for bit). Their last
    // switch moves with the batch's step count, so that the chatter window (kChatterSteps)
    // counts their own steps.
    waiting.clear();
    for (std::size_t i = 0; i < b.n_; ++i)
      if (b.status_[i] == Status::Active && !(b.t_[i] + h <= limit)) {
        waiting.push_back(std::uint32_t(i));
        b.status_[i] = Status::Timeout;
      }
    auto resume = [&] {
      for (const std::uint32_t i : waiting) {
        b.status_[i] = Status::Active;
        b.last_switch_[i] += 1.0;
      }
    };
    try {
      step(b);
    } catch (...) {
      resume();
      throw;
    }
    ++steps;
    resume();
  }
}

Vec3 Integrator::airVelocity(const Vec3& p) const {
  double s[col::kCount] = {};
  s[col::kX] = p[0];
  s[col::kY] = p[1];
  s[col::kZ] = p[2];
  const Air a = airAt(impl_->C, s, nullptr);
  return {a.wx, a.wy, a.wz};
}

LaneDiagnostics Integrator::diagnose(const ParticleBatch& b, std::size_t i) const {
  return diagnose(b, i, b.get(i));
}

LaneDiagnostics Integrator::diagnose(const ParticleBatch& b, std::size_t i, const FragmentState& f) const {
  const Ctx& C = impl_->C;
  double s[col::kCount] = {};
  for (int k = 0; k < 3; ++k) {
    s[col::kX + k] = f.position[k];
    s[col::kU + k] = f.velocity[k];
  }
  LaneDiagnostics d;
  const Air a = airAt(C, s, nullptr);
  d.air = {a.wx, a.wy, a.wz};
  const double vx = s[col::kU] - a.wx, vy = s[col::kV] - a.wy, vz = s[col::kW] - a.wz;
  d.speed_rel = std::sqrt(vx * vx + vy * vy + vz * vz);
  const std::size_t np = b.paddedSize();
  const double lf = b.param(par::kLiftFactor)[i], df = b.param(par::kDragFactor)[i];
  (void)np;
  if (cfg_.model != Model::Dof6) {
    s[col::kDelta] = f.delta;
    double sa, ca, vp, rx, ry;
    detail::Rhs34<detail::Aero34FlatPlate, true>::angleOfAttack(s, a.wx, a.wy, sa, ca, vp, rx, ry);
    d.alpha = std::atan2(sa, ca);
    if (cfg_.aero == AeroModel::FlatPlateEmpirical) {
      flat_plate::coefficients(flat_plate::pieceOf(sa, ca), sa, ca, d.cl, d.cd, d.cm);
    } else if (cfg_.aero == AeroModel::Table) {
      const AeroCoeffs1 k = cfg_.table->eval(d.alpha);
      d.cl = k.cl;
      d.cd = k.cd;
      d.cm = k.cm;
    } else if (cfg_.aero == AeroModel::SphereDrag) {
      d.cd = cfg_.sphere_drag_coefficient;
    }
    d.cl *= lf;
    d.cd *= df;
    return d;
  }
  for (int k = 0; k < 4; ++k) s[col::kQ1 + k] = f.q[k];
  double vb[3];
  detail::Rhs6<detail::Aero6None>::bodyVelocity(s, a.wx, a.wy, a.wz, vb);
  d.alpha = std::atan2(vb[2], vb[0]);                                    // eq 3.64, four-quadrant
  d.beta = d.speed_rel > 0 ? std::asin(std::clamp(vb[1] / d.speed_rel, -1.0, 1.0)) : 0.0;  // eq 3.65
  double cf[3] = {0, 0, 0}, cmv[3] = {0, 0, 0};
  if (cfg_.aero == AeroModel::FlatPlate6Dof) {
    const int p = flat_plate::piece6(std::fabs(vb[2]), std::sqrt(vb[0] * vb[0] + vb[1] * vb[1]));
    flat_plate::coefficients6(p, vb, cf, cmv, d.cl, d.cd, d.cm, lf, df);
    return d;
  }
  detail::RhsContext rc = C.rhs;
  if (cfg_.aero == AeroModel::Table6) detail::Aero6Table::coeffs(rc, vb, -1, lf, df, cf, cmv);
  if (cfg_.aero == AeroModel::SphereDrag) detail::Aero6Sphere::coeffs(rc, vb, -1, lf, df, cf, cmv);
  // Generic: drag along -v, lift the magnitude of the rest, Cm the body pitching moment.
  if (d.speed_rel > 0) {
    const double fv = (cf[0] * vb[0] + cf[1] * vb[1] + cf[2] * vb[2]) / d.speed_rel;
    d.cd = -fv;
    double perp = 0;
    for (int k = 0; k < 3; ++k) {
      const double c = cf[k] - fv * vb[k] / d.speed_rel;
      perp += c * c;
    }
    d.cl = std::sqrt(perp);
  }
  d.cm = cmv[1];
  return d;
}

}  // namespace icetraj::kernel
