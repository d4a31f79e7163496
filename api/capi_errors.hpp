#pragma once
// The C API's boundary (private to api/): each entry point runs its body in guarded(), which
// catches every C++ exception, maps it to an icetraj_status and keeps its message, prefixed with
// the entry point's name, for icetraj_last_error() on this thread. Nothing thrown inside the
// engine crosses into C.
#include <string>

#include "icetraj.h"
#include "kernel/error.hpp"

namespace icetraj::capi {

/// Keeps "<call>: <message>" (the message alone when it already starts with the call's name) as
/// this thread's last error and returns `status`.
icetraj_status fail(const char* call, icetraj_status status, const std::string& message);

/// Clears this thread's last error (a call that succeeds leaves none).
void clearError();

/// The status of an icetraj::Error that is neither an InputError nor a WriteError: an internal
/// check (ICETRAJ_CHECK) is ICETRAJ_ERROR_INTERNAL, anything else (a file that cannot be read)
/// ICETRAJ_ERROR_IO.
icetraj_status errorStatus(const Error& e);

/// This thread's last error ("" after a call that succeeded).
const char* lastError();

/// Runs body() (which returns nothing, or throws) for the entry point `call`; ICETRAJ_OK when it
/// returns.
template <class Body>
icetraj_status guarded(const char* call, Body&& body) noexcept;

}  // namespace icetraj::capi

#include "capi_errors_impl.hpp"
