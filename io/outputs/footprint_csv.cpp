#include "io/outputs/footprint_csv.hpp"

#include "io/common/files.hpp"
#include "io/common/number_text.hpp"

namespace icetraj::io {

std::vector<std::string> footprintAxisNames(const Footprint& fp) {
  std::vector<std::string> names{axisName(fp.frame().e1, "e1")};
  if (fp.dims() == 2) names.push_back(axisName(fp.frame().e2, "e2"));
  return names;
}

void writeFootprintCsv(const std::filesystem::path& path, const Footprint& fp) { writeFileAtomic(path, footprintCsv(fp)); }

std::string footprintCsv(const Footprint& fp) {
  const auto names = footprintAxisNames(fp);
  std::string s;
  for (const auto& n : names) s += n + "_m,";
  s += "probability\n";
  const auto& bins = fp.bins();
  auto row = [&](const Footprint::Key& k, std::int64_t count) {
    const auto c = fp.binCenter(k);
    appendDouble(s, c[0]);
    s += ',';
    if (fp.dims() == 2) {
      appendDouble(s, c[1]);
      s += ',';
    }
    appendDouble(s, fp.probability(count));
    s += '\n';
  };
  if (fp.dims() == 1 && !bins.empty()) {
    const std::int64_t lo = bins.begin()->first[0], hi = bins.rbegin()->first[0];
    // Dense rows (zeros included) read better as a histogram, unless a stray crossing would
    // make millions of empty rows.
    constexpr std::int64_t kMaxDenseRows = 1'000'000;
    if (static_cast<double>(hi) - static_cast<double>(lo) < kMaxDenseRows) {
      auto it = bins.begin();
      for (std::int64_t k = lo; k <= hi; ++k) {
        std::int64_t count = 0;
        if (it != bins.end() && it->first[0] == k) count = (it++)->second;
        row({k, 0}, count);
      }
    } else {
      for (const auto& [k, n] : bins) row(k, n);
    }
  } else {
    for (const auto& [k, n] : bins) row(k, n);
  }
  return s;
}

}  // namespace icetraj::io
