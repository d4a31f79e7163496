#pragma once
// Double to float rounded toward -inf or +inf, for Embree's float boxes that must hold every point
// the exact double-precision tests accept (cell_locator.cpp, surface_walls.cpp).
#include <cmath>
#include <limits>

namespace icetraj::mesh::detail {

inline float roundDown(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

inline float roundUp(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace icetraj::mesh::detail
