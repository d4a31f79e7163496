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
  std::string s = "[";  // (appended: GCC 12 warns -Wrestrict, a false positive, on "[" + std::string)
  for (int k = 0; k < 3; ++k) (s += k ? ", " : "") += messageNumber(v[static_cast<std::size_t>(k)]);
  return s + "]";
}

}  // namespace icetraj::io
