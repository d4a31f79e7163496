#pragma once
// (A public header, not detail/: kernel/flat_plate.hpp, which a consumer of the installed package
// includes, uses these macros.)
// The right-hand sides must be inlined into the `omp simd` lane loops, or the loops stay
// scalar (a call per lane): GCC's heuristics decline to inline functions this size by itself.
// ICETRAJ_LAMBDA_INLINE goes after a lambda's parameter list, for the same reason.
#if defined(__GNUC__)
#define ICETRAJ_INLINE inline __attribute__((always_inline))
#define ICETRAJ_LAMBDA_INLINE __attribute__((always_inline))
#else
#define ICETRAJ_INLINE inline
#define ICETRAJ_LAMBDA_INLINE
#endif
