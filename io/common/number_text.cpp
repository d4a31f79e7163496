#include "io/common/number_text.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace icetraj::io {

void appendDouble(std::string& out, double v) {
  // std::to_chars: exact round trip like %.17g, deterministic, and about 10x faster, which
  // matters for full trajectories.
  if (!std::isfinite(v)) {
    out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    return;
  }
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::string formatDouble(double v) {
  std::string s;
  appendDouble(s, v);
  return s;
}

std::string messageNumber(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

std::string messageVector(const std::array<double, 3>& v) {
  return "[" + messageNumber(v[0]) + ", " + messageNumber(v[1]) + ", " + messageNumber(v[2]) + "]";
}

}  // namespace icetraj::io
