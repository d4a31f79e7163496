// libFuzzer target: io::readSu2, the mesh alone (tests/fuzz/corpus/su2/ holds the seeds).
#include "tests/fuzz/fuzz_mesh_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return icetraj::fuzz::fuzzMesh(data, size, "su2", [](const std::string& p) { return icetraj::io::readSu2(p); });
}
