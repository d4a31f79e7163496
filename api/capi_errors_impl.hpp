#pragma once
// guarded()'s body: included by capi_errors.hpp only.
#include <exception>
#include <new>
#include <stdexcept>

#include "io/common/files.hpp"
#include "kernel/error.hpp"

namespace icetraj::capi {

template <class Body>
icetraj_status guarded(Body&& body) noexcept {
  try {
    clearError();
    body();
    return ICETRAJ_OK;
  } catch (const InputError& e) {
    return fail(ICETRAJ_ERROR_INPUT, e.what());
  } catch (const std::bad_alloc&) {
    return fail(ICETRAJ_ERROR_MEMORY, "out of memory");
  } catch (const io::WriteError& e) {
    return fail(ICETRAJ_ERROR_IO, e.what());
  } catch (const Error& e) {
    return fail(errorStatus(e), e.what());
  } catch (const std::exception& e) {
    return fail(ICETRAJ_ERROR_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(ICETRAJ_ERROR_INTERNAL, "internal error: an unknown exception");
  }
}

}  // namespace icetraj::capi
