#pragma once
// A sine-cosine pair that GCC can vectorise inside `omp simd` loops.
// Why not std::sin and std::cos: GCC fuses the pair into one sincos call, which has no vector
// version in libmvec, and the whole loop then silently stays scalar. This is
// the Cephes algorithm (Moshier): Cody-Waite reduction by pi/4 in three parts and the Cephes
// minimax polynomials; about 1 ulp for |x| < 1e9, which covers any orientation angle a
// trajectory reaches. Pure arithmetic, no branches, no table.
#include <cmath>

#include "kernel/force_inline.hpp"

namespace icetraj::kernel::detail {

ICETRAJ_INLINE void sincosSimd(double x, double& s, double& c) {
  constexpr double kFourOverPi = 1.27323954473516268615;
  constexpr double kDP1 = 7.85398125648498535156E-1;
  constexpr double kDP2 = 3.77489470793079817668E-8;
  constexpr double kDP3 = 2.69515142907905952645E-15;
  const double ax = std::fabs(x);
  // Octant arithmetic in doubles: AVX2 has no double -> int64 vector conversion, and an int
  // conversion would keep the whole loop scalar.
  double y = std::floor(ax * kFourOverPi);
  y += y - 2.0 * std::floor(0.5 * y);           // round the octant up to even
  const double j = y - 8.0 * std::floor(0.125 * y);  // 0, 2, 4 or 6
  const double z = ((ax - y * kDP1) - y * kDP2) - y * kDP3;
  const double zz = z * z;
  const double ps =
      z + z * zz *
              (((((1.58962301576546568060E-10 * zz - 2.50507477628578072866E-8) * zz + 2.75573136213857245213E-6) *
                     zz -
                 1.98412698295895385996E-4) *
                    zz +
                8.33333333332211858878E-3) *
                   zz -
               1.66666666666666307295E-1);
  const double pc =
      1.0 - 0.5 * zz +
      zz * zz *
          (((((-1.13585365213876817300E-11 * zz + 2.08757008419747316778E-9) * zz - 2.75573141792967388112E-7) * zz +
             2.48015872888517045348E-5) *
                zz -
            1.38888888888730564116E-3) *
               zz +
           4.16666666666665929218E-2);
  // Octant j in {0, 2, 4, 6}: (sin, cos) = (ps, pc), (pc, -ps), (-ps, -pc), (-pc, ps).
  const bool swap = j == 2.0 || j == 6.0;
  const double s0 = swap ? pc : ps;
  const double c0 = swap ? ps : pc;
  const double ssign = j >= 4.0 ? -1.0 : 1.0;
  const double csign = j == 2.0 || j == 4.0 ? -1.0 : 1.0;
  s = (x < 0.0 ? -ssign : ssign) * s0;
  c = csign * c0;
}

}  // namespace icetraj::kernel::detail
