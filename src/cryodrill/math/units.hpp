// Unit conversions that SI inside still needs: scenario files, CSV files and
// figures give temperatures in degrees C, the engine keeps them in K.
#pragma once

namespace cryodrill {

constexpr double kCelsiusToKelvin = 273.15;  // K at 0 degrees C
constexpr double kAbsoluteZeroC = -kCelsiusToKelvin;

}  // namespace cryodrill
