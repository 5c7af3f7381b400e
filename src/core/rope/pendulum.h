// The payload's swing under the crane tip, linearised about hanging at rest: a massless rope of
// length l from the exit point (where it leaves the last sheave) to the hook, and a rigid body of
// mass m whose centre of mass hangs a below the hook, inertia I about the swing axis through it
// (a compound, two-degree-of-freedom pendulum). With theta the rope's angle and phi the body's,
//   M = [m l^2, m l a; m l a, m a^2 + I],  K = diag(m g l, m g a),  det(K - w^2 M) = 0:
//   m l^2 I w^4 - m g l (m a^2 + m a l + I) w^2 + m^2 g^2 l a = 0.
// The lower root is the swing (about the pendulum of length l + a for a small body), the upper
// one the body rocking on its hook.
#ifndef AHC_CORE_ROPE_PENDULUM_H_
#define AHC_CORE_ROPE_PENDULUM_H_

namespace ahc {

struct SwingModes {
  double period = 0;          // the swing [s]
  double rocking_period = 0;  // the body rocking about its hook [s] (0: none, I = 0 or a = 0)
};

// l, a [m] (a >= 0), m [kg], I [kg m^2] about the centre of mass, g [m/s^2]; l > 0, m > 0.
SwingModes CompoundPendulumModes(double rope_length, double hook_to_centre, double mass,
                                 double inertia, double g);

// The swing of a payload (weight W [N], mass M [kg], its added mass included where it is in
// water) at the end of a rope with mass (length L [m], weight w and mass mu per length [N/m],
// [kg/m]), a point at the rope's end: Rayleigh's estimate with the straight mode shape u = x / L
// (an upper bound on the frequency, within a few % while the rope weighs less than the payload):
//   w^2 = (W + w L / 2) / (L (M + mu L / 3)).  Returns the period [s].
double HeavyRopeSwingPeriod(double length, double rope_weight, double rope_mass,
                            double payload_weight, double payload_mass);

}  // namespace ahc

#endif  // AHC_CORE_ROPE_PENDULUM_H_
