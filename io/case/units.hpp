#pragma once
// Units of case-file quantities (docs/case_files.md "Units"): "220 kt", "15000 ft", "0.0166 lbf*ft*s",
// "1.7793 slug/ft^3", "-9 degC", "9.81 m s^-2". Everything is converted to SI on load.
//
// Unit expressions: unit names joined by '*' or a space (product) and '/' (quotient), each
// optionally raised to an integer power with '^' ("s^-2", "ft^3"); parentheses group
// ("kg/(m s)"). A '/' divides by the one term that follows it: "kg/m s" is kg s / m and
// "kg/m/s" is kg / (m s). "1/s" is allowed.
//
// Temperatures: degC and degF are affine. Standing alone ("-9 degC") they give an absolute
// temperature, converted to kelvin. Inside any compound expression, or raised to a power
// ("0.0065 degC/m", "degC^2"), they mean a temperature *difference* (1 degC = 1 K,
// 1 degF = 1 degR = 5/9 K). K and degR are always absolute scales with no offset.
//
// Angles are a dimension of their own, so an angle given where a length is expected
// ("145.63 deg" for fragment.length) is an error. Rotational damping (N m s) and moments of
// inertia carry no angle dimension: "per radian" is implied, as in thesis eq 3.32.
//
// Errors are icetraj::InputError whose message says what is wrong with the text, without a
// file location ("expected a length, got \"145.63 deg\" (an angle)"); io/case/case_file.cpp adds the
// key path and the line.
#include <string>
#include <string_view>

namespace icetraj::io {

/// Exponents of the base dimensions (length, mass, time, temperature, angle).
struct Dimension {
  int length = 0, mass = 0, time = 0, temperature = 0, angle = 0;

  friend constexpr bool operator==(const Dimension&, const Dimension&) = default;
  constexpr Dimension operator*(const Dimension& o) const {
    return {length + o.length, mass + o.mass, time + o.time, temperature + o.temperature, angle + o.angle};
  }
  constexpr Dimension operator/(const Dimension& o) const {
    return {length - o.length, mass - o.mass, time - o.time, temperature - o.temperature, angle - o.angle};
  }
  constexpr Dimension pow(int n) const { return {length * n, mass * n, time * n, temperature * n, angle * n}; }
};

/// Dimensions of the case file's quantities.
namespace dims {
inline constexpr Dimension kNone{};
inline constexpr Dimension kLength{1, 0, 0, 0, 0};
inline constexpr Dimension kMass{0, 1, 0, 0, 0};
inline constexpr Dimension kTime{0, 0, 1, 0, 0};
inline constexpr Dimension kTemperature{0, 0, 0, 1, 0};
inline constexpr Dimension kAngle{0, 0, 0, 0, 1};
inline constexpr Dimension kArea = kLength.pow(2);
inline constexpr Dimension kVolume = kLength.pow(3);
inline constexpr Dimension kVelocity = kLength / kTime;
inline constexpr Dimension kAcceleration = kVelocity / kTime;
inline constexpr Dimension kDensity = kMass / kVolume;
inline constexpr Dimension kForce = kMass * kAcceleration;
inline constexpr Dimension kPressure = kForce / kArea;
inline constexpr Dimension kInertia = kMass * kArea;            // kg m^2
inline constexpr Dimension kDamping = kInertia / kTime;         // N m s = kg m^2 / s
inline constexpr Dimension kAngularVelocity = kAngle / kTime;   // rad/s
inline constexpr Dimension kEnergy = kForce * kLength;           // J (damage criteria)
inline constexpr Dimension kMomentum = kMass * kVelocity;        // kg m/s (damage criteria)
}  // namespace dims

/// A unit expression resolved to SI: si = factor * value + offset.
struct Unit {
  double factor = 1.0;
  double offset = 0.0;  // K; nonzero only for a lone degC or degF (absolute temperature)
  Dimension dim;
};

/// A parsed "<number> [unit]" string. (Not `si_value`: <signal.h> defines that name as a macro.)
struct Quantity {
  double value_si = 0.0;  // SI value; for a lone degC/degF the absolute temperature in K
  Dimension dim;          // dimensionless for a bare number
  bool has_unit = false;  // false for a bare number ("15000"): see quantityToSI
  double offset = 0.0;    // K: value_si - offset is the value read as a temperature difference
};

/// Unit system of bare numbers (the case file's `units:` key).
enum class UnitSystem : unsigned char { SI, US };

/// Parses a unit expression alone ("slug/ft^3", "lbf*ft*s", "m s^-2", "degC").
Unit parseUnit(std::string_view expr);

/// Parses "<number> [unit]" ("220 kt", "-9 degC", "1e-4 s", "2.5in"); a bare number has no unit.
Quantity parseQuantity(std::string_view text);

/// value in `unit`, converted to SI; throws when `unit` is not of dimension `expected`.
double toSI(double value, std::string_view unit, Dimension expected);

/**
 * The unit a bare number takes for a quantity of dimension `d` in `system`: the system's base
 * combination. si: m, kg, s, K; us: ft, slug, s, degR (degF for an absolute temperature alone).
 * Angles are degrees in both systems (docs/case_files.md), so a bare angular velocity is deg/s.
 * Compound dimensions combine the bases: us velocity ft/s, density slug/ft^3, damping
 * slug ft^2/s (= lbf ft s), acceleration ft/s^2, area ft^2, inertia slug ft^2.
 */
Unit bareUnit(Dimension d, UnitSystem system);

/**
 * A scalar of a case file in SI: "<number> <unit>" of dimension `expected`, or a bare number in
 * bareUnit(expected, system).
 * @param difference read a temperature as a difference (no affine offset), e.g. a standard
 *        deviation: "2 degC" is 2 K and a bare 2 in `us` is 10/9 K.
 */
double quantityToSI(std::string_view text, Dimension expected, UnitSystem system, bool difference = false);

/// "a length", "a velocity", "an angle", "a plain number", ... for messages.
std::string dimensionName(Dimension d);

/// The dimension in SI base units: "kg m^2 s^-1", "rad s^-1", "1" when dimensionless.
std::string toString(Dimension d);

}  // namespace icetraj::io
