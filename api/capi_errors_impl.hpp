#pragma once
// guarded()'s body: included by capi_errors.hpp only.
#include <exception>
#include <new>
#include <stdexcept>

#include "api/engine.hpp"
#include "io/common/files.hpp"
#include "kernel/error.hpp"

namespace icetraj::capi {

template <class Body>
icetraj_status guarded(const char* call, Body&& body) noexcept {
  try {
    clearError();
    body();
    return ICETRAJ_OK;
  } catch (const api::StateError& e) {
    return fail(call, ICETRAJ_ERROR_STATE, e.what());
  } catch (const InputError& e) {
    return fail(call, ICETRAJ_ERROR_INPUT, e.what());
  } catch (const std::bad_alloc&) {
    return fail(call, ICETRAJ_ERROR_MEMORY, "out of memory");
  } catch (const io::WriteError& e) {
    return fail(call, ICETRAJ_ERROR_IO, e.what());
  } catch (const Error& e) {
    return fail(call, errorStatus(e), e.what());
  } catch (const std::exception& e) {
    return fail(call, ICETRAJ_ERROR_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(call, ICETRAJ_ERROR_INTERNAL, "internal error: an unknown exception");
  }
}

}  // namespace icetraj::capi
