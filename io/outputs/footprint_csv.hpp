#pragma once
// footprint.csv (docs/case_files.md "Outputs"): the histogram of the stop-plane crossings.
#include <filesystem>
#include <string>
#include <vector>

#include "io/results/tally.hpp"

namespace icetraj::io {

/// The column names of footprint.csv's in-plane coordinates: {"y"} or {"y", "z"} for a plane
/// normal to x, "e1"/"e2" for an axis that is not a coordinate axis.
std::vector<std::string> footprintAxisNames(const Footprint& fp);

/**
 * footprint.csv (atomically): 1D: `<a1>_m,probability`, every bin from the lowest to the highest
 * crossed one (zeros included); 2D: `<a1>_m,<a2>_m,probability`, the crossed bins only, sorted
 * by e1 then e2 index. Coordinates are bin centres in plane coordinates (m; planeCoords: for a
 * plane normal to x, y and z themselves); probability = count / all samples.
 */
void writeFootprintCsv(const std::filesystem::path& path, const Footprint& fp);
/// footprint.csv's text (what writeFootprintCsv writes).
std::string footprintCsv(const Footprint& fp);

}  // namespace icetraj::io
