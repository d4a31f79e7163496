#pragma once
// exceedance.csv (docs/case_files.md "Outputs"): the exceedance curves of kinetic energy and mass
// over each target's hits, for the targets that have damage criteria (targets[].criteria).
#include <filesystem>
#include <string>
#include <vector>

#include "io/case/case.hpp"
#include "io/results/results.hpp"

namespace icetraj::io {

/// Whether a case writes exceedance.csv: some target has criteria.
bool writesExceedance(const Case& c);

/**
 * exceedance.csv's text: `target,quantity,x,exceed_hits,p_exceed_and_hit,p_exceed_given_hit`,
 * for each target with criteria (case order), quantity `kinetic_energy` (x in J) then `mass`
 * (kg), one row per point of exceedanceCurve (x ascending): exceed_hits = #{hit and X > x},
 * p_exceed_and_hit = exceed_hits / samples and p_exceed_given_hit = exceed_hits / hits, over all
 * the campaign's samples. A target without hits has no rows. Deterministic (formatDouble).
 */
std::string exceedanceCsv(const Case& c, const std::vector<SampleResult>& samples);
/// Writes it (atomically).
void writeExceedanceCsv(const std::filesystem::path& path, const Case& c, const std::vector<SampleResult>& samples);

}  // namespace icetraj::io
