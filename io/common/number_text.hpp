#pragma once
// Numbers as text in every file icetraj writes: the shortest form that reads back to the same
// double, so that runs compare byte for byte and values round-trip.
#include <array>
#include <string>

namespace icetraj::io {

/// The shortest text that reads back to v (std::to_chars); "nan", "inf", "-inf" when not finite.
std::string formatDouble(double v);
/// Appends formatDouble(v) to out, without a temporary string (the trajectory writers' hot path).
void appendDouble(std::string& out, double v);

/// A number for a message, to 6 significant digits ("0.3048", "1e-05"); not for data files.
std::string messageNumber(double v);
/// "[x, y, z]" of messageNumber's.
std::string messageVector(const std::array<double, 3>& v);

}  // namespace icetraj::io
