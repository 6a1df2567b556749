// Mathematical constants and unit conversions used across the project: the one definition of
// pi and of the r/min conversion (SI inside, r/min only at the edges: flags, columns, text).
#pragma once

namespace shearer {

/// pi, to double precision.
inline constexpr double kPi = 3.14159265358979323846;
/// 2 pi.
inline constexpr double kTwoPi = 2.0 * kPi;
/// One revolution per minute in rad/s (pi / 30). Multiply a speed in r/min by it for rad/s.
inline constexpr double kRadPerSPerRpm = kPi / 30.0;
/// One rad/s in r/min (30 / pi). Multiply a speed in rad/s by it for r/min.
inline constexpr double kRpmPerRadPerS = 30.0 / kPi;
/// One degree in rad.
inline constexpr double kRadPerDeg = kPi / 180.0;

}  // namespace shearer
