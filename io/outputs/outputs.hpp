#pragma once
// Output writers of a campaign (docs/case_files.md "Outputs", the user-facing contract), one
// header each: samples.csv (samples_csv.hpp), footprint.csv (footprint_csv.hpp), summary.json
// (summary_json.hpp), trajectories/ (trajectory_files.hpp), impacts.vtu (impacts.hpp) and
// exceedance.csv (exceedance_csv.hpp).
// Numbers are printed by formatDouble (io/common/number_text.hpp): the shortest text that reads
// back. Every whole file is written atomically (io/common/files.hpp); a write the disk refuses
// throws WriteError naming the file.
#include "io/common/files.hpp"
#include "io/outputs/exceedance_csv.hpp"
#include "io/outputs/footprint_csv.hpp"
#include "io/outputs/impacts.hpp"
#include "io/outputs/samples_csv.hpp"
#include "io/outputs/summary_json.hpp"
#include "io/outputs/trajectory_files.hpp"
