#pragma once
// Damage criteria of a target (docs/case_files.md "targets[].criteria"): named conditions on the
// fragment's state where it reaches the target, all of one criterion joined by AND, e.g.
// {name: damaging, kinetic_energy: ">= 40 J", mass: ">= 100 g"} (the 40 J / 100 g thresholds of
// wind-turbine ice-throw risk studies). Plain data and the text of one condition; the case-file
// parser (case_file.cpp) reads the list, io/results/criteria_eval.hpp evaluates it.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/case/units.hpp"

namespace icetraj::io {

/// A quantity of the state at the target (the crossing point on the stop plane), SI.
enum class CriterionQuantity : std::uint8_t {
  KineticEnergy,  ///< kinetic_energy, J: translational 1/2 m |v|^2, v in the airplane frame (samples.csv's)
  Mass,           ///< mass, kg
  Momentum,       ///< momentum, kg m/s: m |v|, v in the airplane frame
  Speed,          ///< speed, m/s: |v| in the airplane frame, the impact speed on the airplane part
};

enum class CriterionOp : std::uint8_t { Ge, Gt, Le, Lt };

/// One condition "<quantity> <op> <threshold>".
struct CriterionCondition {
  CriterionQuantity quantity = CriterionQuantity::KineticEnergy;
  CriterionOp op = CriterionOp::Ge;
  double threshold = 0;  // SI
};

/// A named criterion: every condition holds (AND). Never empty once parsed.
struct CriterionSpec {
  std::string name;
  std::vector<CriterionCondition> conditions;
  int line = 0;  // of the criterion in the case file (messages); 0 when unknown
};

/// The case file's names of the quantities, in the order messages list them.
inline constexpr std::string_view kCriterionQuantityNames[] = {"kinetic_energy", "mass", "momentum", "speed"};

/// The quantity a case-file key names ("kinetic_energy", ...), or nullopt.
std::optional<CriterionQuantity> criterionQuantityNamed(std::string_view key);
/// The case file's name of a quantity.
std::string_view toString(CriterionQuantity q);
/// ">=", ">", "<=", "<".
std::string_view toString(CriterionOp op);
/// The quantity's dimension (energy, mass, momentum, velocity).
Dimension dimensionOf(CriterionQuantity q);

/**
 * Parses one condition's text, "<op> <number> [unit]" (">= 40 J", "> 0.1 kg", "<= 30 m/s"): op one
 * of >=, >, <=, <; a bare number takes the unit system's unit (bareUnit). Throws InputError whose
 * message says what is wrong without a location ("expected an energy, got \"100 g\" (a mass)"); the
 * parser adds the key path and the line.
 */
CriterionCondition parseCriterionCondition(CriterionQuantity q, std::string_view text, UnitSystem system);

/// The condition as the case file would write it, in SI: ">= 40 J".
std::string toString(const CriterionCondition& c);

}  // namespace icetraj::io
