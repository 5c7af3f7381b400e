#include "core/rope/pendulum.h"

#include <cmath>
#include <numbers>

namespace ahc {

SwingModes CompoundPendulumModes(double rope_length, double hook_to_centre, double mass,
                                 double inertia, double g) {
  const double l = rope_length, a = hook_to_centre, m = mass;
  const double two_pi = 2 * std::numbers::pi;
  SwingModes s;
  // A point mass (I = 0) or a body hung at its centre (a = 0): one pendulum of length l + a.
  if (inertia <= 0 || a <= 0) {
    s.period = two_pi * std::sqrt((l + a) / g);
    return s;
  }
  // A w^4 + B w^2 + C = 0 (header), divided by m l.
  const double qa = l * inertia;
  const double qb = -g * (m * a * a + m * a * l + inertia);
  const double qc = m * g * g * a;
  const double root = std::sqrt(qb * qb - 4 * qa * qc);  // > 0: the modes never coincide
  // The smaller root without cancellation (qb < 0): w1^2 = 2 qc / (-qb + root).
  const double w1 = std::sqrt(2 * qc / (-qb + root));
  const double w2 = std::sqrt((-qb + root) / (2 * qa));
  s.period = two_pi / w1;
  s.rocking_period = two_pi / w2;
  return s;
}

double HeavyRopeSwingPeriod(double length, double rope_weight, double rope_mass,
                            double payload_weight, double payload_mass) {
  const double w2 = (payload_weight + 0.5 * rope_weight * length) /
                    (length * (payload_mass + rope_mass * length / 3));
  return 2 * std::numbers::pi / std::sqrt(w2);
}

}  // namespace ahc
