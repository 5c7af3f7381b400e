// Vessel motion in six degrees of freedom from displacement RAOs (issue #16), and the rigid-body
// kinematics of a point on the vessel (the crane tip, the MRU).
//
// Frames: world z up, z = 0 at mean sea level. The vessel frame: x forward (bow), y to port,
// z up, origin at the vessel's reference point (the RAO origin). Motions at that point:
// surge, sway, heave [m] in the world frame and roll, pitch, yaw [rad] as Z-Y-X Euler angles,
// R = Rz(yaw) Ry(pitch) Rx(roll): roll positive port up, pitch positive bow down, yaw positive
// bow to port.
// Waves: long-crested, travelling toward `direction` [deg] in the vessel frame, counter-clockwise
// from the bow (0 following, 90 beam waves from starboard, 180 head), the convention of OrcaFlex
// and WAMIT (beta: angle of propagation to the x axis).
// Motion of DOF j from the wave components eta = sum_i a_i cos(omega_i t + phase_i) at the
// reference point:  q_j(t) = r(t) sum_i Re(R_j(omega_i, beta) a_i e^{i(omega_i t + phase_i)}),
// R_j = |R_j| e^{-i lag_j}, with r(t) the sea's C2 start-up ramp.
#ifndef AHC_CORE_SEA_VESSEL_MOTION_H_
#define AHC_CORE_SEA_VESSEL_MOTION_H_

#include <array>
#include <complex>
#include <istream>
#include <span>
#include <string>
#include <vector>

#include "core/base/params.h"
#include "core/sea/sea_state.h"

namespace ahc {

constexpr int kDofs = 6;  // surge, sway, heave, roll, pitch, yaw
using Rao6 = std::array<std::complex<double>, kDofs>;  // translations m/m, rotations rad/m

// A displacement-RAO table, read from a CSV (layout in plugin/README.md, "RAO tables"):
//   period,direction,surge_amp,surge_phase,sway_amp,...,yaw_amp,yaw_phase
// period [s], direction [deg, the convention above], amplitudes [m/m] and [deg/m], phases [deg,
// lag]. A full grid: every period with every direction, directions in [0, 360) around the whole
// circle (no gap over 45 deg).
class RaoTable {
 public:
  static RaoTable Read(const std::string& path, const std::string& what);  // throws ConfigError
  static RaoTable Parse(std::istream& in, const std::string& path, const std::string& what);

  // Interpolated linearly in period and (circularly) in direction, on the complex values;
  // periods outside the table take its end values. direction in rad.
  Rao6 At(double period, double direction) const;

  // Refuses (ConfigError, `what` naming the table) an amplitude past the bounds [m/m], [deg/m].
  void CheckPlausible(const std::string& what, double max_translation,
                      double max_rotation_deg) const;

  const std::vector<double>& periods() const { return periods_; }
  const std::vector<double>& directions() const { return directions_; }  // [rad]

 private:
  std::vector<double> periods_, directions_;
  std::vector<Rao6> values_;  // period-major
};

struct VesselMotionParams {
  enum class Motion { kHeave, kSixDof };
  Motion motion = Motion::kHeave;
  std::string rao_file;  // six_dof: the RAO table
  double rao_max_translation = 5;  // [m/m] plausibility of the table
  double rao_max_rotation = 30;    // [deg/m]
  static std::span<const ParamSpec> Specs();
  static VesselMotionParams From(const ParamSet& set);
};

// The controller's remote heave (issue #16): where its MRU is mounted (a plant fact, as the MRU's
// delay and noise are) and the controller's nominal lever arm from it to the crane tip.
struct RemoteHeaveParams {
  bool remote = true;                      // turn the MRU's motions into the crane tip's heave
  std::array<double, 3> mru_position{};    // [m] vessel frame
  double angle_noise = 0;                  // [rad] white noise on the MRU's roll and pitch
  std::array<double, 3> lever_error{};     // [m] nominal crane tip - true crane tip
  static std::span<const ParamSpec> Specs();
  static RemoteHeaveParams From(const ParamSet& set);
};

// Position, velocity and acceleration of the six motions (surge..yaw).
struct VesselPose {
  std::array<double, kDofs> q{}, qd{}, qdd{};
};

// The six motions of a sea state through an RAO table: immutable, shared by threads.
class VesselMotion {
 public:
  // `direction` [rad], each component's plus its direction_offset (a swell system's own). The
  // sea's surface components (SeaState::SurfaceComponents(); a regular
  // sea's amplitude is the wave amplitude here). Throws ConfigError for a file sea (heave only).
  VesselMotion(const SeaState& sea, const RaoTable& raos, double direction);

  VesselPose At(double t) const;  // ramp included
  // The complex motion amplitude of DOF j per component (R_j a_i, before the wave phase).
  struct Component {
    double omega, phase;
    Rao6 c;
  };
  const std::vector<Component>& components() const { return components_; }
  double ramp() const { return ramp_; }

 private:
  std::vector<Component> components_;
  double ramp_;
};

// The same stepped at a fixed dt as rotating phasors (HeaveStepper's scheme: exact at every
// multiple of kResync steps, a function of the step alone).
class VesselMotionStepper {
 public:
  VesselMotionStepper(const VesselMotion* motion, double dt);
  VesselPose At(double t);
  double dt() const { return dt_; }

 private:
  const VesselMotion* motion_;
  double dt_;
  PhasorBank bank_;
  long step_ = -2;
  VesselPose last_;
};

// Rigid-body kinematics of the vessel frame (Z-Y-X Euler angles).
struct Rotation {
  double m[3][3];
  static Rotation FromEuler(double roll, double pitch, double yaw);
  std::array<double, 3> Apply(const std::array<double, 3>& v) const;
};
// The rigid body the vessel drive moves (the vessel's subtree at qpos0): mass, centre of mass and
// inertia about the body's origin, in its frame, accumulated body by body.
struct RigidInertia {
  double mass = 0;                  // [kg]
  std::array<double, 3> com{};      // [m] (after Finish)
  double about_origin[3][3] = {};   // [kg m^2]
  // A body of `mass` at centre r, with `inertia` about that centre (both in the frame), row-major:
  // the parallel-axis theorem.
  void Add(double mass, const std::array<double, 3>& r, const double inertia[3][3]);
  void Finish();  // the centre of mass from the first moment
  std::array<double, 3> first_moment{};  // [kg m]
};

// Newton-Euler for a rigid body moving with pose p (its origin's acceleration, the Euler
// angles' rates): the force at the origin (world frame) and the moment about it (body frame)
// that give it that motion against gravity g (world, e.g. (0, 0, -9.81)), Coriolis included:
//   F = m (a - g + R (alpha x c + w x (w x c))),  M = I_o alpha + w x I_o w + m c x R^T (a - g).
struct Wrench {
  std::array<double, 3> force{}, moment{};
};
Wrench DriveWrench(const RigidInertia& body, const VesselPose& p,
                   const std::array<double, 3>& gravity);

// The vertical motion of point r (body frame) of a rigid body whose origin is dz above its
// reference height, with R its rotation, v and a the origin's velocity and acceleration (world)
// and w, alpha its angular velocity and acceleration (body frame): the point's height change
// from where it is at R = I, its vertical velocity and acceleration.
HeaveSample PointHeave(const Rotation& rot, double dz, const std::array<double, 3>& v,
                       const std::array<double, 3>& a, const std::array<double, 3>& w,
                       const std::array<double, 3>& alpha, const std::array<double, 3>& r);

// Body-frame angular velocity and acceleration from the Euler angles and their rates.
void BodyRates(const VesselPose& p, std::array<double, 3>* omega, std::array<double, 3>* alpha);
// Quaternion (w, x, y, z) of R.
std::array<double, 4> EulerQuaternion(double roll, double pitch, double yaw);
// Roll and pitch of a rotation, the inverse of FromEuler for |pitch| < 90 deg.
void RollPitch(const Rotation& r, double* roll, double* pitch);

// The heave of a point at `lever` (vessel frame) from the heave, roll and pitch measured at
// another point (the MRU), lever = r_point - r_mru. Exact (no small-angle form): the vertical
// row of R is (-sin pitch, cos pitch sin roll, cos pitch cos roll), free of yaw, so
//   z_point = z_mru + (-sin(theta) lx + cos(theta) sin(phi) ly + (cos(theta) cos(phi) - 1) lz).
double RemoteHeave(double heave, double roll, double pitch, const std::array<double, 3>& lever);

}  // namespace ahc

#endif  // AHC_CORE_SEA_VESSEL_MOTION_H_
