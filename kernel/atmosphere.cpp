#include "kernel/atmosphere.hpp"

#include <cmath>
#include <sstream>

#include "kernel/error.hpp"

namespace icetraj::kernel {

namespace {
constexpr double kT0 = 288.15;          // K, sea level
constexpr double kP0 = 101325.0;        // Pa
constexpr double kLapse = 0.0065;       // K/m, troposphere
constexpr double kG0 = 9.80665;         // m/s^2
constexpr double kR = 287.05287;        // J/(kg K), dry air
constexpr double kTropopause = 11000.0; // m
}  // namespace

AirState isaAtmosphere(double h, std::optional<double> temperature) {
  if (!std::isfinite(h) || h < -610.0 || h > 20000.0) {
    std::ostringstream os;
    os << "atmosphere.pressure_altitude must be within -610 m .. 20000 m (got " << h << " m)";
    throw InputError(os.str());
  }
  const double n = kG0 / (kR * kLapse);
  double t_isa, p;
  if (h <= kTropopause) {
    t_isa = kT0 - kLapse * h;
    p = kP0 * std::pow(t_isa / kT0, n);
  } else {
    const double t11 = kT0 - kLapse * kTropopause;
    const double p11 = kP0 * std::pow(t11 / kT0, n);
    t_isa = t11;
    p = p11 * std::exp(-kG0 * (h - kTropopause) / (kR * t11));
  }
  const double t = temperature.value_or(t_isa);
  if (!std::isfinite(t) || t <= 0.0) {
    std::ostringstream os;
    os << "atmosphere.temperature must be > 0 K (got " << t << " K)";
    throw InputError(os.str());
  }
  return {p, t, p / (kR * t)};
}

}  // namespace icetraj::kernel
