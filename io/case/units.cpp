#include "io/case/units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>
#include <system_error>

#include "kernel/error.hpp"

namespace icetraj::io {
namespace {

using namespace dims;

// Exact definitions: international foot and pound, lbf = lbm * standard gravity.
constexpr double kFoot = 0.3048;
constexpr double kInch = 0.0254;
constexpr double kLbm = 0.45359237;
constexpr double kLbf = 4.4482216152605;
constexpr double kSlug = kLbf / kFoot;  // 14.5939029372... kg: 1 lbf*ft*s is exactly 1 slug*ft^2/s
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRankine = 5.0 / 9.0;

struct UnitDef {
  std::string_view name;
  double factor;
  Dimension dim;
};

// Names are case-sensitive. No generic SI prefixes: only the names listed here are accepted,
// which keeps "min", "in", "ms" and friends unambiguous.
constexpr UnitDef kUnits[] = {
    // length
    {"m", 1.0, kLength}, {"meter", 1.0, kLength}, {"meters", 1.0, kLength}, {"metre", 1.0, kLength},
    {"metres", 1.0, kLength}, {"cm", 0.01, kLength}, {"mm", 1e-3, kLength}, {"um", 1e-6, kLength},
    {"\xC2\xB5m", 1e-6, kLength}, {"km", 1e3, kLength}, {"ft", kFoot, kLength}, {"foot", kFoot, kLength},
    {"feet", kFoot, kLength}, {"in", kInch, kLength}, {"inch", kInch, kLength}, {"inches", kInch, kLength},
    {"yd", 0.9144, kLength}, {"mi", 1609.344, kLength}, {"nmi", 1852.0, kLength},
    // velocity
    {"kt", 1852.0 / 3600.0, kVelocity}, {"kts", 1852.0 / 3600.0, kVelocity}, {"kn", 1852.0 / 3600.0, kVelocity},
    {"knot", 1852.0 / 3600.0, kVelocity}, {"knots", 1852.0 / 3600.0, kVelocity},
    {"mph", 1609.344 / 3600.0, kVelocity}, {"fps", kFoot, kVelocity},
    // mass
    {"kg", 1.0, kMass}, {"g", 1e-3, kMass}, {"lbm", kLbm, kMass}, {"slug", kSlug, kMass},
    {"slugs", kSlug, kMass},
    // force, energy, power
    {"N", 1.0, kForce}, {"kN", 1e3, kForce}, {"lbf", kLbf, kForce}, {"J", 1.0, kForce * kLength},
    {"W", 1.0, kForce * kLength / kTime},
    // time
    {"s", 1.0, kTime}, {"sec", 1.0, kTime}, {"ms", 1e-3, kTime}, {"min", 60.0, kTime}, {"h", 3600.0, kTime},
    {"hr", 3600.0, kTime}, {"Hz", 1.0, kTime.pow(-1)},
    // angle
    {"rad", 1.0, kAngle}, {"radian", 1.0, kAngle}, {"radians", 1.0, kAngle}, {"deg", kDeg, kAngle},
    {"degree", kDeg, kAngle}, {"degrees", kDeg, kAngle}, {"\xC2\xB0", kDeg, kAngle},
    {"rev", 2.0 * std::numbers::pi, kAngle}, {"rpm", 2.0 * std::numbers::pi / 60.0, kAngularVelocity},
    // temperature: degC and degF here are the sizes of a degree (differences); a lone
    // degC/degF is handled as an absolute temperature in parseUnit.
    {"K", 1.0, kTemperature}, {"degR", kRankine, kTemperature}, {"degC", 1.0, kTemperature},
    {"\xC2\xB0" "C", 1.0, kTemperature}, {"degF", kRankine, kTemperature},
    {"\xC2\xB0" "F", kRankine, kTemperature},
    // pressure
    {"Pa", 1.0, kPressure}, {"hPa", 100.0, kPressure}, {"kPa", 1e3, kPressure}, {"MPa", 1e6, kPressure},
    {"bar", 1e5, kPressure}, {"mbar", 100.0, kPressure}, {"psi", kLbf / (kInch * kInch), kPressure},
    {"psf", kLbf / (kFoot * kFoot), kPressure}, {"atm", 101325.0, kPressure}, {"inHg", 3386.389, kPressure},
};

bool isAffineCelsius(std::string_view s) { return s == "degC" || s == "\xC2\xB0" "C"; }
bool isAffineFahrenheit(std::string_view s) { return s == "degF" || s == "\xC2\xB0" "F"; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

[[noreturn]] void unitError(const std::string& msg) { throw InputError(msg); }

// Recursive-descent parser of a unit expression:
//   expr   := term { ('*' | '/' | juxtaposition) term }
//   term   := factor [ ('^' | '**') ['('] int [')'] ]
//   factor := name | '(' expr ')' | '1'
class UnitParser {
 public:
  explicit UnitParser(std::string_view s) : s_(s) {}

  Unit parseAll() {
    skipSpace();
    if (atEnd()) unitError("empty unit");
    Unit u = expr();
    skipSpace();
    if (!atEnd()) unitError("unexpected '" + std::string(1, s_[pos_]) + "' in unit \"" + std::string(s_) + "\"");
    return u;
  }

 private:
  bool atEnd() const { return pos_ >= s_.size(); }
  char peek() const { return atEnd() ? '\0' : s_[pos_]; }
  void skipSpace() {
    while (!atEnd() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
  }
  static bool isNameByte(unsigned char c) {
    // ASCII letters, and the UTF-8 lead/continuation bytes of the degree and micro signs.
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == 0xC2 || c == 0xB0 || c == 0xB5;
  }
  bool startsFactor() const {
    const auto c = static_cast<unsigned char>(peek());
    return isNameByte(c) || c == '(' || c == '1';
  }

  Unit expr() {
    Unit u = term();
    for (;;) {
      const std::size_t save = pos_;
      skipSpace();
      if (atEnd() || peek() == ')') {
        pos_ = save;
        return u;
      }
      char op = '*';
      if (peek() == '*' && !(pos_ + 1 < s_.size() && s_[pos_ + 1] == '*')) {
        ++pos_;
      } else if (peek() == '/') {
        op = '/';
        ++pos_;
      } else if (!startsFactor()) {
        pos_ = save;
        return u;
      }
      skipSpace();
      const Unit t = term();
      if (op == '*') {
        u.factor *= t.factor;
        u.dim = u.dim * t.dim;
      } else {
        u.factor /= t.factor;
        u.dim = u.dim / t.dim;
      }
    }
  }

  Unit term() {
    Unit u = factor();
    skipSpace();
    bool power = false;
    if (peek() == '^') {
      ++pos_;
      power = true;
    } else if (peek() == '*' && pos_ + 1 < s_.size() && s_[pos_ + 1] == '*') {
      pos_ += 2;
      power = true;
    }
    if (power) {
      skipSpace();
      const bool paren = peek() == '(';
      if (paren) ++pos_;
      const int n = integer();
      if (paren) {
        skipSpace();
        if (peek() != ')') unitError("missing ')' after the power in unit \"" + std::string(s_) + "\"");
        ++pos_;
      }
      u.factor = std::pow(u.factor, n);
      u.dim = u.dim.pow(n);
    }
    return u;
  }

  int integer() {
    std::size_t start = pos_;
    if (peek() == '-' || peek() == '+') ++pos_;
    while (!atEnd() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
    std::string_view digits = s_.substr(start, pos_ - start);
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    int n = 0;
    const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (digits.empty() || r.ec != std::errc() || r.ptr != digits.data() + digits.size() || n < -12 || n > 12)
      unitError("expected an integer power (-12 to 12) after '^' in unit \"" + std::string(s_) + "\"");
    return n;
  }

  Unit factor() {
    skipSpace();
    if (peek() == '(') {
      ++pos_;
      Unit u = expr();
      skipSpace();
      if (peek() != ')') unitError("missing ')' in unit \"" + std::string(s_) + "\"");
      ++pos_;
      return u;
    }
    if (peek() == '1') {
      ++pos_;
      return Unit{};
    }
    const std::size_t start = pos_;
    while (!atEnd() && isNameByte(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    const std::string_view name = s_.substr(start, pos_ - start);
    if (name.empty()) {
      if (atEnd()) unitError("unit \"" + std::string(s_) + "\" ends where a unit name was expected");
      unitError("unexpected '" + std::string(1, s_[pos_]) + "' in unit \"" + std::string(s_) + "\"");
    }
    for (const UnitDef& d : kUnits)
      if (d.name == name) return Unit{d.factor, 0.0, d.dim};
    if (name == "lb" || name == "lbs")
      unitError("ambiguous unit \"" + std::string(name) + "\": write lbm (mass) or lbf (force)");
    unitError("unknown unit \"" + std::string(name) + "\"");
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace

Unit parseUnit(std::string_view expr) {
  const std::string_view e = trim(expr);
  if (isAffineCelsius(e)) return Unit{1.0, 273.15, kTemperature};
  if (isAffineFahrenheit(e)) return Unit{kRankine, 459.67 * kRankine, kTemperature};
  return UnitParser(e).parseAll();
}

Quantity parseQuantity(std::string_view text) {
  const std::string_view t = trim(text);
  std::string_view num = t;
  bool negative = false;
  if (!num.empty() && (num.front() == '+' || num.front() == '-')) {
    negative = num.front() == '-';
    num.remove_prefix(1);
  }
  // from_chars would accept "inf" and "nan": insist on a digit or a point first.
  if (num.empty() || !((num.front() >= '0' && num.front() <= '9') || num.front() == '.'))
    unitError("not a number");
  double v = 0;
  const auto r = std::from_chars(num.data(), num.data() + num.size(), v, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) unitError("number out of range");
  if (r.ec != std::errc()) unitError("not a number");
  if (negative) v = -v;
  const std::string_view rest = trim(num.substr(static_cast<std::size_t>(r.ptr - num.data())));
  Quantity q;
  if (rest.empty()) {
    q.value_si = v;
    return q;
  }
  const Unit u = parseUnit(rest);
  q.value_si = v * u.factor + u.offset;
  q.dim = u.dim;
  q.has_unit = true;
  q.offset = u.offset;
  if (!std::isfinite(q.value_si)) unitError("number out of range");
  return q;
}

double toSI(double value, std::string_view unit, Dimension expected) {
  const Unit u = parseUnit(unit);
  if (u.dim != expected)
    unitError("expected " + dimensionName(expected) + ", got \"" + fmt(value) + " " + std::string(trim(unit)) +
              "\" (" + dimensionName(u.dim) + ")");
  return value * u.factor + u.offset;
}

Unit bareUnit(Dimension d, UnitSystem system) {
  if (system == UnitSystem::US && d == kTemperature) return Unit{kRankine, 459.67 * kRankine, kTemperature};
  const bool us = system == UnitSystem::US;
  const double length = us ? kFoot : 1.0;
  const double mass = us ? kSlug : 1.0;
  const double temperature = us ? kRankine : 1.0;
  Unit u;
  u.dim = d;
  u.factor = std::pow(length, d.length) * std::pow(mass, d.mass) * std::pow(temperature, d.temperature) *
             std::pow(kDeg, d.angle);
  return u;
}

double quantityToSI(std::string_view text, Dimension expected, UnitSystem system, bool difference) {
  Quantity q;
  try {
    q = parseQuantity(text);
  } catch (const InputError& e) {
    const std::string why = e.what();
    if (why == "not a number")
      unitError("expected " + dimensionName(expected) + ", got \"" + std::string(trim(text)) + "\"");
    unitError("expected " + dimensionName(expected) + ", got \"" + std::string(trim(text)) + "\" (" + why + ")");
  }
  if (!q.has_unit) {
    const Unit u = bareUnit(expected, system);
    return q.value_si * u.factor + (difference ? 0.0 : u.offset);
  }
  if (q.dim != expected) {
    const Dimension missing = expected / q.dim;
    const bool only_angle = missing.angle != 0 && missing == kAngle.pow(missing.angle);
    unitError("expected " + dimensionName(expected) + ", got \"" + std::string(trim(text)) + "\" (" +
              dimensionName(q.dim) + (only_angle ? "; angles need a unit: rad or deg, e.g. rad/s" : "") + ")");
  }
  return difference ? q.value_si - q.offset : q.value_si;
}

std::string dimensionName(Dimension d) {
  struct Named {
    Dimension dim;
    std::string_view name;
  };
  static constexpr Named kNames[] = {
      {kNone, "a plain number"},
      {kLength, "a length"},
      {kMass, "a mass"},
      {kTime, "a time"},
      {kTemperature, "a temperature"},
      {kAngle, "an angle"},
      {kArea, "an area"},
      {kVolume, "a volume"},
      {kVelocity, "a velocity"},
      {kAcceleration, "an acceleration"},
      {kDensity, "a density"},
      {kForce, "a force"},
      {kPressure, "a pressure"},
      {kInertia, "a moment of inertia"},
      {kDamping, "a rotational damping (torque x time, e.g. N m s)"},
      {kAngularVelocity, "an angular velocity"},
      {kForce * kLength, "an energy or torque"},
      {kMomentum, "a momentum"},
      {kForce * kLength / kTime, "a power"},
      {kTime.pow(-1), "a frequency (1/time)"},
      {kAngle.pow(2), "a solid angle"},
  };
  for (const Named& n : kNames)
    if (n.dim == d) return std::string(n.name);
  return "a quantity in " + toString(d);
}

std::string toString(Dimension d) {
  const std::array<std::pair<std::string_view, int>, 5> parts{{
      {"kg", d.mass}, {"m", d.length}, {"s", d.time}, {"K", d.temperature}, {"rad", d.angle}}};
  std::string out;
  for (const auto& [sym, n] : parts) {
    if (n == 0) continue;
    if (!out.empty()) out += ' ';
    out += sym;
    if (n != 1) {
      out += '^';
      out += std::to_string(n);
    }
  }
  return out.empty() ? "1" : out;
}

}  // namespace icetraj::io
