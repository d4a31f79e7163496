#include "io/case/criteria.hpp"

#include <cmath>

#include "io/common/number_text.hpp"
#include "kernel/error.hpp"

namespace icetraj::io {

namespace {

struct OpName {
  std::string_view text;
  CriterionOp op;
};
// Two-character operators first, so that ">=" is not read as ">" followed by "= 40 J".
constexpr OpName kOps[] = {{">=", CriterionOp::Ge}, {"<=", CriterionOp::Le}, {">", CriterionOp::Gt}, {"<", CriterionOp::Lt}};

/// "an energy", ... as the message about a criterion's value says it.
std::string_view expectedName(CriterionQuantity q) {
  switch (q) {
    case CriterionQuantity::KineticEnergy: return "an energy";
    case CriterionQuantity::Mass: return "a mass";
    case CriterionQuantity::Momentum: return "a momentum";
    case CriterionQuantity::Speed: return "a speed";
  }
  return "?";
}

/// The SI unit each quantity is written back in (toString of a condition).
std::string_view siUnit(CriterionQuantity q) {
  switch (q) {
    case CriterionQuantity::KineticEnergy: return "J";
    case CriterionQuantity::Mass: return "kg";
    case CriterionQuantity::Momentum: return "kg m/s";
    case CriterionQuantity::Speed: return "m/s";
  }
  return "?";
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::optional<CriterionQuantity> criterionQuantityNamed(std::string_view key) {
  for (std::size_t i = 0; i < std::size(kCriterionQuantityNames); ++i)
    if (kCriterionQuantityNames[i] == key) return static_cast<CriterionQuantity>(i);
  return std::nullopt;
}

std::string_view toString(CriterionQuantity q) { return kCriterionQuantityNames[static_cast<std::size_t>(q)]; }

std::string_view toString(CriterionOp op) {
  for (const OpName& o : kOps)
    if (o.op == op) return o.text;
  return "?";
}

Dimension dimensionOf(CriterionQuantity q) {
  switch (q) {
    case CriterionQuantity::KineticEnergy: return dims::kEnergy;
    case CriterionQuantity::Mass: return dims::kMass;
    case CriterionQuantity::Momentum: return dims::kMomentum;
    case CriterionQuantity::Speed: return dims::kVelocity;
  }
  return dims::kNone;
}

CriterionCondition parseCriterionCondition(CriterionQuantity q, std::string_view text, UnitSystem system) {
  const std::string_view s = trim(text);
  CriterionCondition c;
  c.quantity = q;
  const OpName* found = nullptr;
  for (const OpName& o : kOps)
    if (s.substr(0, o.text.size()) == o.text) {
      found = &o;
      break;
    }
  if (!found)
    throw InputError("expected \"<op> <value> <unit>\" with op one of >=, >, <=, < (e.g. \">= 40 J\"), got \"" +
                     std::string(s) + "\"");
  c.op = found->op;
  const std::string_view value = trim(s.substr(found->text.size()));
  if (value.empty()) throw InputError("expected a value after \"" + std::string(found->text) + "\", got nothing");
  const Dimension want = dimensionOf(q);
  const Quantity v = parseQuantity(value);
  if (v.has_unit && v.dim != want)
    throw InputError("expected " + std::string(expectedName(q)) + " (e.g. " + std::string(siUnit(q)) + "), got \"" +
                     std::string(value) + "\" (" + dimensionName(v.dim) + ")");
  const Unit bare = bareUnit(want, system);
  c.threshold = v.has_unit ? v.value_si : bare.factor * v.value_si + bare.offset;
  if (!std::isfinite(c.threshold)) throw InputError("expected a finite value, got \"" + std::string(value) + "\"");
  return c;
}

std::string toString(const CriterionCondition& c) {
  return std::string(toString(c.op)) + " " + formatDouble(c.threshold) + " " + std::string(siUnit(c.quantity));
}

}  // namespace icetraj::io
