// libFuzzer target: io::readCgns (tests/fuzz/corpus/cgns/ holds the seeds).
#include "tests/fuzz/fuzz_mesh_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return icetraj::fuzz::fuzzMesh(data, size, "cgns", [](const std::string& p) { return icetraj::io::readCgns(p); });
}
