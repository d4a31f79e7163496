#pragma once
// International Standard Atmosphere (ICAO Doc 7488, up to 20 km pressure altitude).
// The thesis' 2D cases fly at 15000 ft pressure altitude and -9 degC (section 6.1).
#include <optional>

namespace icetraj::kernel {

struct AirState {
  double pressure;     // Pa
  double temperature;  // K
  double density;      // kg/m^3
};

/// ISA pressure at a pressure altitude (m, -610 m to 20 km) and the density at the given
/// temperature (K), or at the ISA temperature when none is given.
AirState isaAtmosphere(double pressure_altitude, std::optional<double> temperature = std::nullopt);

}  // namespace icetraj::kernel
