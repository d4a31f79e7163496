#pragma once
// The right-hand sides must be inlined into the `omp simd` lane loops, or the loops stay
// scalar (a call per lane): GCC's heuristics decline to inline functions this size by itself.
#if defined(__GNUC__)
#define ICETRAJ_INLINE inline __attribute__((always_inline))
#else
#define ICETRAJ_INLINE inline
#endif
