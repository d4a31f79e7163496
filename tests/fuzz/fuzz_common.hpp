#pragma once
// Shared pieces of the libFuzzer targets (tests/fuzz/fuzz_*.cpp, issue 6). Each target feeds its
// input to one parser and accepts only the failures a user may see: icetraj::InputError (the
// message a broken file must give) and, after a successful read, the same checks the program
// runs next (buildMesh, polyhedron). Anything else (a crash, a sanitizer report, another
// exception type, a hang) is a finding. The readers that take a path read the input from a
// temporary file, one per process.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "kernel/error.hpp"

namespace icetraj::fuzz {

/// Writes the input to /tmp/icetraj-fuzz-<pid>.<ext> (the same file every run) and returns its path.
inline const std::string& tempInput(const std::uint8_t* data, std::size_t size, const char* ext) {
  static const std::string path = "/tmp/icetraj-fuzz-" + std::to_string(::getpid()) + "." + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  return path;
}

inline std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace icetraj::fuzz

/// Runs `body`, swallowing icetraj::InputError only.
#define ICETRAJ_FUZZ_EXPECTED(body) \
  do {                              \
    try {                           \
      body;                         \
    } catch (const ::icetraj::InputError&) { \
    }                               \
  } while (0)
