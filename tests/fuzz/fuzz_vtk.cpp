// libFuzzer target: io::readVtk (tests/fuzz/corpus/vtk/ holds the seeds).
#include "tests/fuzz/fuzz_mesh_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return icetraj::fuzz::fuzzMesh(data, size, "vtk", [](const std::string& p) { return icetraj::io::readVtk(p); });
}
