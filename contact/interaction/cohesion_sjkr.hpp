// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Sub-model `cohesion_sjkr`: simplified JKR cohesion (force = energy density x contact area),
/// as LIGGGHTS' `cohesion sjkr`. Active when the pair's cohesion energy density k_coh > 0.
#include <cmath>

namespace interlock::laws {

/// Simplified JKR cohesion: attractive force k_coh x A while in contact (on B, along -n), with A
/// the area of the circle in which the two undeformed surfaces intersect: A = 2 pi R* delta to
/// first order in delta (two spheres: pi (R^2 - (R - delta/2)^2) with R* = R/2; sphere on a
/// plane: pi (2 R delta - delta^2) with R* = R). That is LIGGGHTS' `cohesion sjkr` convention
/// (the same k_coh gives the same force), and twice the Hertz contact area pi R* delta that
/// interlock used before 2026-12-18.
struct CohesionSJKR {
  static constexpr const char* kName = "cohesion_sjkr";
  static double force(double k_coh, double R_star, double delta) { return k_coh * 2 * M_PI * R_star * delta; }
};

}  // namespace interlock::laws
