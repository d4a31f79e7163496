// The C API's version, errors and threads (icetraj.h).
#include <omp.h>

#include <string>
#include <string_view>

#include "capi_errors.hpp"

namespace icetraj::capi {
namespace {
thread_local std::string t_last_error;
}  // namespace

icetraj_status fail(icetraj_status status, std::string message) {
  t_last_error = std::move(message);
  return status;
}

void clearError() { t_last_error.clear(); }

const char* lastError() { return t_last_error.c_str(); }

icetraj_status errorStatus(const Error& e) {
  return std::string_view(e.what()).starts_with("internal check failed") ? ICETRAJ_ERROR_INTERNAL : ICETRAJ_ERROR_IO;
}

}  // namespace icetraj::capi

extern "C" {

const char* icetraj_version(void) { return ICETRAJ_VERSION; }

const char* icetraj_last_error(void) { return icetraj::capi::lastError(); }

icetraj_status icetraj_set_threads(int threads) {
  return icetraj::capi::guarded([&] {
    if (threads < 0)
      throw icetraj::InputError("icetraj_set_threads: threads must be >= 0 (0: all cores), got " + std::to_string(threads));
    omp_set_num_threads(threads > 0 ? threads : omp_get_num_procs());
  });
}

}  // extern "C"
