#include "kernel/flowfield.hpp"

#include <atomic>
#include <cmath>

#include "kernel/error.hpp"

namespace icetraj::kernel {

namespace {
std::uint64_t nextFlowFieldId() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

FlowField::FlowField() : id_(nextFlowFieldId()) {}
FlowField::FlowField(const FlowField&) : id_(nextFlowFieldId()) {}
FlowField& FlowField::operator=(const FlowField&) {
  id_ = nextFlowFieldId();
  return *this;
}

PointSample samplePoint(const FlowField& field, const Vec3& p, std::int32_t* cell) {
  double x = p[0], y = p[1], z = p[2];
  PointSample r;
  std::uint8_t act = 1;
  std::int32_t c = cell ? *cell : -1;
  FlowQuery q;
  q.n = 1;
  q.x = &x;
  q.y = &y;
  q.z = &z;
  q.active = &act;
  q.u = &r.velocity[0];
  q.v = &r.velocity[1];
  q.w = &r.velocity[2];
  q.rho = &r.rho;
  q.cell = &c;
  q.flag = &r.flag;
  field.sample(q);
  if (cell) *cell = c;
  return r;
}

namespace {
/// sample() of a closed-form field: velocity(p) and whether p is inside the body (a wall).
template <class Velocity, class Inside>
void sampleAnalytic(const FlowQuery& q, Velocity&& velocity, Inside&& inside) {
  for (std::size_t i = 0; i < q.n; ++i) {
    if (q.active && !q.active[i]) continue;
    const Vec3 p{q.x[i], q.y[i], q.z[i]};
    const Vec3 v = velocity(p);
    q.u[i] = v[0];
    q.v[i] = v[1];
    q.w[i] = v[2];
    if (q.flag) q.flag[i] = inside(p) ? kFlowWall : kFlowOk;
  }
}
}  // namespace

void UniformFlow::sample(const FlowQuery& q) const {
  for (std::size_t i = 0; i < q.n; ++i) {
    q.u[i] = w_[0];
    q.v[i] = w_[1];
    q.w[i] = w_[2];
    if (q.flag) q.flag[i] = kFlowOk;
  }
}

CylinderFlow::CylinderFlow(const Vec3& freestream, double radius, const Vec3& center)
    : u_(freestream), c_(center), a_(radius) {
  if (!(radius > 0) || !std::isfinite(radius)) throw InputError("flowfield.radius must be > 0");
  if (freestream[2] != 0.0) throw InputError("flowfield.velocity: a cylinder's freestream must lie in the x-y plane");
}

Vec3 CylinderFlow::velocityAt(const Vec3& p) const {
  // Complex potential W(z) = conj(U) z + U a^2 / z, U = Ux + i Uy; dW/dz = u - i v.
  const double x = p[0] - c_[0], y = p[1] - c_[1];
  const double r2 = x * x + y * y;
  if (r2 == 0.0) return {0, 0, 0};
  // a^2 / z^2 = a^2 conj(z)^2 / |z|^4
  const double k = a_ * a_ / (r2 * r2);
  const double zr = x * x - y * y, zi = -2 * x * y;  // conj(z)^2
  const double fr = k * zr, fi = k * zi;             // a^2 / z^2
  // U * f
  const double ufr = u_[0] * fr - u_[1] * fi, ufi = u_[0] * fi + u_[1] * fr;
  const double dwr = u_[0] - ufr, dwi = -u_[1] - ufi;  // conj(U) - U f
  return {dwr, -dwi, 0.0};
}

void CylinderFlow::sample(const FlowQuery& q) const {
  sampleAnalytic(q, [&](const Vec3& p) { return velocityAt(p); }, [&](const Vec3& p) {
    const double dx = p[0] - c_[0], dy = p[1] - c_[1];
    return dx * dx + dy * dy < a_ * a_;
  });
}

SphereFlow::SphereFlow(const Vec3& freestream, double radius, const Vec3& center)
    : u_(freestream), c_(center), a_(radius) {
  if (!(radius > 0) || !std::isfinite(radius)) throw InputError("flowfield.radius must be > 0");
}

Vec3 SphereFlow::velocityAt(const Vec3& p) const {
  // phi = U.r (1 + a^3 / (2 r^3)); grad phi = U (1 + a^3/(2 r^3)) - 3 a^3 (U.r) r / (2 r^5).
  const double x = p[0] - c_[0], y = p[1] - c_[1], z = p[2] - c_[2];
  const double r2 = x * x + y * y + z * z;
  if (r2 == 0.0) return {0, 0, 0};
  const double r = std::sqrt(r2);
  const double a3 = a_ * a_ * a_;
  const double k1 = 1.0 + a3 / (2 * r2 * r);
  const double udr = u_[0] * x + u_[1] * y + u_[2] * z;
  const double k2 = 1.5 * a3 * udr / (r2 * r2 * r);
  return {u_[0] * k1 - k2 * x, u_[1] * k1 - k2 * y, u_[2] * k1 - k2 * z};
}

void SphereFlow::sample(const FlowQuery& q) const {
  sampleAnalytic(q, [&](const Vec3& p) { return velocityAt(p); }, [&](const Vec3& p) {
    const double dx = p[0] - c_[0], dy = p[1] - c_[1], dz = p[2] - c_[2];
    return dx * dx + dy * dy + dz * dz < a_ * a_;
  });
}

}  // namespace icetraj::kernel
