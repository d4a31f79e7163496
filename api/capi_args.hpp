#pragma once
// The C API's arguments (private to api/): handles, strings and arrays turned into the C++ layer's
// references, strings and spans, with a message naming the argument when one is unusable (a NULL
// pointer, a negative count). The values in the arrays are checked by the C++ layer.
#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "api/engine.hpp"
#include "icetraj.h"
#include "kernel/error.hpp"

// The handles: the C++ objects, and the strings the API hands out from them.
struct icetraj_case {
  icetraj::api::Case c;
  std::string json;  // icetraj_case_json's
};
struct icetraj_result {
  icetraj::api::Result r;
};
struct icetraj_field {
  icetraj::api::Field f;
};
struct icetraj_field_builder {
  icetraj::api::FieldBuilder b;
};
struct icetraj_batch {
  icetraj::api::Batch b;
};

namespace icetraj::capi {

/// *h, or InputError "<name> is NULL".
template <class T>
T& use(T* h, const char* name) {
  if (!h) throw InputError(std::string(name) + " is NULL");
  return *h;
}

/// An output pointer, set to NULL now so that a failed call leaves none dangling.
template <class T>
T** outHandle(T** out) {
  if (!out) throw InputError("out is NULL");
  *out = nullptr;
  return out;
}

/// A C string, or InputError "<name> is NULL".
inline std::string text(const char* s, const char* name) {
  if (!s) throw InputError(std::string(name) + " is NULL");
  return s;
}

/// n items of `per` values at p (n: the count argument's value, named count_name).
template <class T>
std::span<T> array(T* p, std::int64_t n, std::int64_t per, const char* name, const char* count_name = "n") {
  if (n < 0) throw InputError(std::string(count_name) + " = " + std::to_string(n) + ": must be >= 0");
  if (n > std::numeric_limits<std::int64_t>::max() / per / std::int64_t(sizeof(T)))
    throw InputError(std::string(count_name) + " = " + std::to_string(n) + ": too large");
  if (n > 0 && !p) throw InputError(std::string(name) + " is NULL");
  return std::span<T>(p, std::size_t(n * per));
}

/// Three numbers at p.
inline kernel::Vec3 vec3(const double* p, const char* name) {
  if (!p) throw InputError(std::string(name) + " is NULL");
  return {p[0], p[1], p[2]};
}

}  // namespace icetraj::capi
