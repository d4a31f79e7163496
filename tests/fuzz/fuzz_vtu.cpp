// libFuzzer target: io::readVtu (tests/fuzz/corpus/vtu/ holds the seeds).
#include "tests/fuzz/fuzz_mesh_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return icetraj::fuzz::fuzzMesh(data, size, "vtu", [](const std::string& p) { return icetraj::io::readVtu(p); });
}
