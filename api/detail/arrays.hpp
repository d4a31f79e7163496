#pragma once
// The embedding layer's array checks (private to api/): lengths and values named by the argument
// and the index, as every message of api/engine.hpp names them ("u[52] = nan (node 17): not
// finite").
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <span>
#include <string>

#include "kernel/error.hpp"

namespace icetraj::api::detail {

/// "<name>: <size> values for <count> <items> (expected <per * count>)" unless they agree.
inline void checkLength(const char* name, std::size_t size, std::size_t per, std::size_t count, const char* items) {
  if (size != per * count)
    throw InputError(std::string(name) + ": " + std::to_string(size) + " values for " + std::to_string(count) + " " +
                     items + " (expected " + std::to_string(per * count) + ")");
}

/// "<name>: <size> values, not a whole number of <per>-value <items>" unless size is one.
inline void checkWhole(const char* name, std::size_t size, std::size_t per, const char* what) {
  if (size % per != 0)
    throw InputError(std::string(name) + ": " + std::to_string(size) + " values, not " + what);
}

/// The first value v of `values` that is not ok(v): "<name>[i] = v (<item> i / per): <why>"
/// (without the item when per is 0).
template <class Ok>
void checkValues(const char* name, std::span<const double> values, std::size_t per, const char* item, Ok&& ok,
                 const char* why) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!ok(values[i])) {
      std::ostringstream os;
      os << name << "[" << i << "] = " << values[i];
      if (per > 0) os << " (" << item << " " << i / per << ")";
      os << ": " << why;
      throw InputError(os.str());
    }
}

inline bool finite(double v) { return std::isfinite(v); }
inline bool positive(double v) { return v > 0 && std::isfinite(v); }
inline bool nonNegative(double v) { return v >= 0 && std::isfinite(v); }

/// "<name> = v: <why>" unless ok(v), for one number.
template <class Ok>
void checkNumber(const char* name, double v, Ok&& ok, const char* why) {
  if (!ok(v)) {
    std::ostringstream os;
    os << name << " = " << v << ": " << why;
    throw InputError(os.str());
  }
}

/// A vector of three finite numbers ("<name>[1] = nan: not finite").
inline void checkVec3(const char* name, const double* v) {
  checkValues(name, std::span<const double>(v, 3), 0, "", finite, "not finite");
}

}  // namespace icetraj::api::detail
