// The C API's version, errors and threads (icetraj.h).
#include <string>
#include <string_view>

#include "capi_errors.hpp"

namespace icetraj::capi {
namespace {
thread_local std::string t_last_error;
}  // namespace

icetraj_status fail(const char* call, icetraj_status status, const std::string& message) {
  // (fail() itself must not throw: an allocation that fails leaves the call's name alone)
  try {
    t_last_error = std::string_view(message).starts_with(call) ? message : std::string(call) + ": " + message;
  } catch (...) {
    t_last_error.clear();
  }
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
  return icetraj::capi::guarded(__func__, [&] { icetraj::api::setThreads(threads); });
}

}  // extern "C"
