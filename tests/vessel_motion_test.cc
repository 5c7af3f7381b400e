// Six-DOF vessel motion from RAOs (src/core/sea/vessel_motion.h): the RAO table's reading and
// refusals, the rigid-body kinematics against Eigen's, and the crane-tip heave spectrum.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <initializer_list>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "src/core/sea/spectrum.h"
#include "src/core/sea/vessel_motion.h"

namespace ahc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
const std::string kDefaultTable = std::string(AHC_SOURCE_DIR) + "/models/rao/supply_vessel.csv";
constexpr char kHeader[] =
    "period,direction,surge_amp,surge_phase,sway_amp,sway_phase,heave_amp,heave_phase,roll_amp,"
    "roll_phase,pitch_amp,pitch_phase,yaw_amp,yaw_phase\n";

// A table on periods 4, 8, 12 s and directions every 30 deg: `row(period, direction)` gives
// the 12 amplitude/phase fields.
template <typename Row>
std::string Table(Row row, double skip_period = -1, double skip_direction = -1) {
  std::ostringstream out;
  out << kHeader;
  for (double p : {4.0, 8.0, 12.0}) {
    for (int d = 0; d < 360; d += 30) {
      if (p == skip_period && d == skip_direction) continue;
      out << p << "," << d << "," << row(p, d) << "\n";
    }
  }
  return out.str();
}

std::string RollOnly(double, double) { return "0,0,0,0,0,0,2,30,0,0,0,0"; }

RaoTable ParseText(const std::string& text) {
  std::istringstream in(text);
  return RaoTable::Parse(in, "test.csv", "rao_file");
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseText(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// An irregular sea from the declared defaults and the given keys.
SeaStateParams Irregular(std::initializer_list<std::pair<const char*, const char*>> keys) {
  ParamSet set(SeaStateParams::Specs(), "sea.");
  set.Set("kind", "irregular");
  for (const auto& [k, v] : keys) set.Set(k, v);
  return SeaStateParams::From(set);
}

SeaState Regular(double amplitude, double period, double ramp = 0) {
  SeaStateParams p;
  p.kind = SeaStateParams::Kind::kRegular;
  p.amplitude = amplitude;
  p.period = period;
  p.ramp = ramp;
  return SeaState(p);
}

TEST(VesselMotion, RigidBodyKinematicsMatchEigen) {
  for (int k = 0; k < 50; ++k) {
    const double roll = 0.3 * std::sin(1.3 * k), pitch = 0.2 * std::cos(0.7 * k),
                 yaw = 0.5 * std::sin(0.3 * k + 1);
    const Eigen::Matrix3d e = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Rotation r = Rotation::FromEuler(roll, pitch, yaw);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.m[i][j], e(i, j), 1e-15);
    }
    const std::array<double, 4> q = EulerQuaternion(roll, pitch, yaw);
    const Eigen::Matrix3d from_q = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    EXPECT_LT((from_q - e).norm(), 1e-14);
    double rr, pp;
    RollPitch(r, &rr, &pp);
    EXPECT_NEAR(rr, roll, 1e-14);
    EXPECT_NEAR(pp, pitch, 1e-14);
    // Remote heave: the exact form against the rotated lever arm.
    const std::array<double, 3> lever = {20.0 * std::cos(k), -12.0 + k * 0.3, 18.2 - k * 0.5};
    const Eigen::Vector3d l(lever[0], lever[1], lever[2]);
    EXPECT_NEAR(RemoteHeave(0.7, roll, pitch, lever), 0.7 + (e * l - l).z(), 1e-13);
  }
}

TEST(VesselMotion, BodyRatesAreTheDerivativeOfTheRotation) {
  // omega_body = (R^T R')^vee and alpha = omega', by central differences of the pose.
  RaoTable table = RaoTable::Read(kDefaultTable, "rao_file");
  const SeaStateParams sp = Irregular({{"hs", "4"}, {"tp", "9"}, {"components", "50"},
                                       {"band_high", "3"}, {"seed", "3"}, {"ramp", "10"}});
  const SeaState sea(sp);
  const VesselMotion motion(sea, table, 135 * kDeg);
  const double h = 1e-4;
  auto rot = [&](double t) {
    const VesselPose p = motion.At(t);
    const Rotation r = Rotation::FromEuler(p.q[3], p.q[4], p.q[5]);
    return Eigen::Matrix3d{{r.m[0][0], r.m[0][1], r.m[0][2]},
                           {r.m[1][0], r.m[1][1], r.m[1][2]},
                           {r.m[2][0], r.m[2][1], r.m[2][2]}};
  };
  auto omega_fd = [&](double t) {
    const Eigen::Matrix3d w = rot(t).transpose() * (rot(t + h) - rot(t - h)) / (2 * h);
    return Eigen::Vector3d(w(2, 1), w(0, 2), w(1, 0));
  };
  double largest = 0;
  for (double t : {5.0, 33.3, 71.9, 140.2}) {
    std::array<double, 3> w, a;
    BodyRates(motion.At(t), &w, &a);
    const Eigen::Vector3d wf = omega_fd(t), af = (omega_fd(t + h) - omega_fd(t - h)) / (2 * h);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(w[i], wf[i], 1e-8) << "t " << t << " axis " << i;
      EXPECT_NEAR(a[i], af[i], 1e-5) << "t " << t << " axis " << i;
      largest = std::max(largest, std::abs(w[i]));
    }
  }
  EXPECT_GT(largest, 1e-3);  // the sea moves the vessel
}

// A swell system at its own direction moves the vessel as the same waves from that direction:
// a swell-only sea (hs 0) at offset -90 deg from a head sea is, bit for bit, the wind-sea system
// of the same seed, Hs, Tp and gamma from 90 deg; and a mixed sea is the sum of its systems.
TEST(VesselMotion, SwellSystemMovesTheVesselFromItsOwnDirection) {
  const RaoTable table = RaoTable::Read(kDefaultTable, "rao_file");
  const auto motion = [&](const SeaStateParams& p, double direction) {
    return VesselMotion(SeaState(p), table, direction * kDeg);
  };
  const VesselMotion swell = motion(Irregular({{"hs", "0"}, {"swell_hs", "1.5"},
                                               {"swell_tp", "12"}, {"swell_direction_offset", "-90"},
                                               {"components", "80"}, {"seed", "5"}}), 180);
  const VesselMotion beam = motion(Irregular({{"hs", "1.5"}, {"tp", "12"}, {"components", "80"},
                                              {"seed", "5"}}), 90);
  const VesselMotion head = motion(Irregular({{"hs", "1.5"}, {"tp", "12"}, {"components", "80"},
                                              {"seed", "5"}}), 180);
  double roll_swell = 0, roll_head = 0;
  for (double t : {3.0, 17.5, 44.4, 95.1, 230.0}) {
    const VesselPose a = swell.At(t), b = beam.At(t), c = head.At(t);
    for (int j = 0; j < kDofs; ++j) EXPECT_EQ(a.q[j], b.q[j]) << t << " " << j;
    roll_swell = std::max(roll_swell, std::abs(a.q[3]));
    roll_head = std::max(roll_head, std::abs(c.q[3]));
  }
  EXPECT_GT(roll_swell, 5 * roll_head);  // the beam swell rolls her; the head sea hardly
}

TEST(VesselMotion, DriveWrenchIsTheRateOfMomentumOfTheRigidBody) {
  // An independent check of the Newton-Euler form: F = dP/dt - m g and, about the centre of
  // mass, M_o - c_w x F = dH_c/dt, P and H_c differentiated numerically along the motion.
  const SeaStateParams sp = Irregular({{"hs", "6"}, {"tp", "10"}, {"components", "60"},
                                       {"band_high", "3"}, {"seed", "7"}, {"ramp", "5"}});
  const SeaState sea(sp);
  const VesselMotion motion(sea, RaoTable::Read(kDefaultTable, "rao_file"), 120 * kDeg);
  RigidInertia body;
  const double hull[3][3] = {{2e8, 0, 0}, {0, 3.3e9, 0}, {0, 0, 3.4e9}};
  const double rod[3][3] = {{60, 5, 0}, {5, 60, 0}, {0, 0, 5}};
  body.Add(6e6, {0, 0, -1}, hull);
  body.Add(4e4, {3, 12, 18}, rod);  // an off-centre mass: c is off every axis
  body.Finish();
  const std::array<double, 3> g = {0, 0, -9.81};
  const double m = body.mass;
  // I_c = I_o - m (|c|^2 E - c c^T)
  Eigen::Matrix3d ic;
  const Eigen::Vector3d c(body.com[0], body.com[1], body.com[2]);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      ic(i, j) = body.about_origin[i][j] - m * ((i == j ? c.squaredNorm() : 0.0) - c(i) * c(j));
    }
  }
  auto state = [&](double t, Eigen::Vector3d* p, Eigen::Vector3d* hc, Eigen::Matrix3d* rot) {
    const VesselPose q = motion.At(t);
    const Rotation r = Rotation::FromEuler(q.q[3], q.q[4], q.q[5]);
    Eigen::Matrix3d rm;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) rm(i, j) = r.m[i][j];
    }
    std::array<double, 3> w, alpha;
    BodyRates(q, &w, &alpha);
    const Eigen::Vector3d ww = rm * Eigen::Vector3d(w[0], w[1], w[2]);
    const Eigen::Vector3d vo(q.qd[0], q.qd[1], q.qd[2]);
    *p = m * (vo + ww.cross(rm * c));
    *hc = rm * ic * rm.transpose() * ww;
    *rot = rm;
  };
  const double h = 1e-4;
  double worst_f = 0, worst_m = 0, largest_f = 0, largest_m = 0;
  for (double t : {3.0, 21.7, 48.2, 90.5}) {
    Eigen::Vector3d p0, p1, h0, h1, pc, hcc;
    Eigen::Matrix3d r0, r1, rc;
    state(t - h, &p0, &h0, &r0);
    state(t + h, &p1, &h1, &r1);
    state(t, &pc, &hcc, &rc);
    const Eigen::Vector3d f = (p1 - p0) / (2 * h) - m * Eigen::Vector3d(g[0], g[1], g[2]);
    const Eigen::Vector3d mo = (h1 - h0) / (2 * h) + (rc * c).cross(f);  // about the origin
    const Wrench wr = DriveWrench(body, motion.At(t), g);
    const Eigen::Vector3d mb = rc.transpose() * mo;  // body frame
    for (int i = 0; i < 3; ++i) {
      worst_f = std::max(worst_f, std::abs(wr.force[i] - f(i)));
      worst_m = std::max(worst_m, std::abs(wr.moment[i] - mb(i)));
    }
    largest_f = std::max(largest_f, (f - m * -Eigen::Vector3d(g[0], g[1], g[2])).norm());
    largest_m = std::max(largest_m, mb.norm());
  }
  std::printf("drive wrench vs momentum rates: force within %.3g N (inertial part up to %.3g N), "
              "moment within %.3g N m (up to %.3g N m)\n", worst_f, largest_f, worst_m, largest_m);
  EXPECT_LT(worst_f, 1e-6 * largest_f);
  EXPECT_LT(worst_m, 1e-6 * largest_m);
  EXPECT_GT(largest_f, 1e5);
}

TEST(VesselMotion, RollOnlyBeamSeaGivesTheCraneTipHeaveOfTheLeverArm) {
  const RaoTable table = ParseText(Table(RollOnly));
  const double a = 0.5, period = 8;
  const VesselMotion motion(Regular(a, period), table, 90 * kDeg);
  const double roll_amplitude = 2 * kDeg * a;  // 2 deg/m
  const std::array<double, 3> tip = {0, 12, 18.2};
  double lo = 1e9, hi = -1e9, roll_hi = 0;
  for (double t = 0; t < 2 * period; t += 0.001) {
    const VesselPose p = motion.At(t);
    for (int j : {0, 1, 2, 4, 5}) ASSERT_EQ(p.q[j], 0.0);
    const double z = RemoteHeave(p.q[2], p.q[3], p.q[4], tip);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
    roll_hi = std::max(roll_hi, p.q[3]);
  }
  EXPECT_NEAR(roll_hi, roll_amplitude, 1e-6);
  const double expected = tip[1] * std::sin(roll_amplitude);
  EXPECT_NEAR(0.5 * (hi - lo), expected, 0.01 * expected);
  // The phase lag: roll peaks 30 deg after the wave crest, sin(wt) = 1 at t = T/4.
  const double t_peak = period / 4 + 30.0 / 360.0 * period;
  EXPECT_NEAR(motion.At(t_peak).q[3], roll_amplitude, 1e-12);
}

TEST(VesselMotion, CraneTipHeaveSpectrumIsTheRaoTransferOfTheWaveSpectrum) {
  const RaoTable table = RaoTable::Read(kDefaultTable, "rao_file");
  const SeaStateParams sp = Irregular({{"hs", "2.5"}, {"tp", "9"}, {"components", "400"},
                                       {"band_high", "3"}, {"seed", "11"}, {"ramp", "0"}});
  const SeaState sea(sp);
  const double beta = 120 * kDeg;
  const VesselMotion motion(sea, table, beta);
  const std::array<double, 3> tip = {-6, 12, 18.2};  // abaft midships, to port
  const double dt = 0.25;
  std::vector<double> z;
  for (double t = 0; t < 8 * 3600; t += dt) {
    const VesselPose p = motion.At(t);
    const Rotation r = Rotation::FromEuler(p.q[3], p.q[4], p.q[5]);
    z.push_back(p.q[2] + r.Apply(tip)[2] - tip[2]);
  }
  const Psd psd = WelchPsd(z, dt, 16384);
  // H_tip = R_heave + y R_roll - x R_pitch (the linear part of the rigid transform), band-averaged
  // over the record's own components: sum |H(omega_i)|^2 a_i^2 / 2 = sum |H|^2 S(omega_i) d_omega.
  auto h_tip = [&](double omega) {
    const Rao6 r = table.At(2 * kPi / omega, beta);
    return r[2] + tip[1] * r[3] - tip[0] * r[4];
  };
  double total = 0;
  for (const WaveComponent& c : sea.components()) {
    total += std::norm(h_tip(c.omega)) * c.amplitude * c.amplitude / 2;
  }
  const double wp = 2 * kPi / sp.tp;
  const double df = psd.frequency[1] - psd.frequency[0];
  int bands = 0;
  for (double w0 = 0.5 * wp; w0 < 2.0 * wp - 1e-9; w0 += 0.15 * wp) {
    const double w1 = w0 + 0.15 * wp;
    double measured = 0, expected = 0;
    for (size_t k = 0; k < psd.frequency.size(); ++k) {
      const double w = 2 * kPi * psd.frequency[k];
      if (w >= w0 && w < w1) measured += psd.density[k] * df;
    }
    for (const WaveComponent& c : sea.components()) {
      if (c.omega >= w0 && c.omega < w1) {
        expected += std::norm(h_tip(c.omega)) * c.amplitude * c.amplitude / 2;
      }
    }
    // Bands that carry the motion (beyond them the transform's small second-order harmonics
    // are not negligible against what the linear RAOs leave).
    if (expected < 0.02 * total) continue;
    ++bands;
    EXPECT_NEAR(measured, expected, 0.05 * expected)
        << "band " << w0 << " to " << w1 << " rad/s";
    std::printf("band %.3f-%.3f rad/s: measured %.5g m^2, |H_tip|^2 S %.5g m^2 (%+.2f %%)\n", w0,
                w1, measured, expected, 100 * (measured / expected - 1));
  }
  EXPECT_GE(bands, 5);
}

TEST(VesselMotion, StepperFollowsTheDirectSumAndRepeatsOnAJump) {
  const RaoTable table = RaoTable::Read(kDefaultTable, "rao_file");
  const SeaStateParams sp = Irregular({{"hs", "8"}, {"tp", "12"}, {"components", "400"},
                                       {"seed", "1"}, {"ramp", "10"}});
  const SeaState sea(sp);
  const VesselMotion motion(sea, table, 150 * kDeg);
  VesselMotionStepper a(&motion, 0.001), b(&motion, 0.001);
  double worst = 0;
  for (long k = 0; k < 600000; ++k) {
    const VesselPose p = a.At(k * 0.001);
    if (k % 9973 == 0) {
      const VesselPose e = motion.At(k * 0.001);
      for (int j = 0; j < kDofs; ++j) worst = std::max(worst, std::abs(p.q[j] - e.q[j]));
      // A fresh stepper jumping to this step gives the same bits.
      const VesselPose jump = b.At(k * 0.001);
      for (int j = 0; j < kDofs; ++j) ASSERT_EQ(jump.q[j], p.q[j]) << k;
    }
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(VesselMotion, DefaultTableIsAFullGridAndInterpolatesCircularly) {
  const RaoTable t = RaoTable::Read(kDefaultTable, "rao_file");
  EXPECT_EQ(t.periods().size(), 55u);
  EXPECT_EQ(t.directions().size(), 24u);
  // Long waves: the vessel follows the surface (heave RAO -> 1, pitch -> the wave slope).
  const Rao6 head = t.At(30, kPi);
  EXPECT_NEAR(std::abs(head[2]), 1.0, 0.1);
  const double k = std::pow(2 * kPi / 30, 2) / 9.81;
  EXPECT_NEAR(std::abs(head[4]), k, 0.15 * k);
  // Circular: 352.5 deg lies between the rows at 345 and 0.
  const Rao6 a = t.At(8, 345 * kDeg), b = t.At(8, 0), m = t.At(8, 352.5 * kDeg);
  for (int j = 0; j < kDofs; ++j) EXPECT_LT(std::abs(m[j] - 0.5 * (a[j] + b[j])), 1e-12);
  const Rao6 wrapped = t.At(8, -7.5 * kDeg);
  for (int j = 0; j < kDofs; ++j) EXPECT_LT(std::abs(m[j] - wrapped[j]), 1e-12);
}

TEST(VesselMotion, BadTablesAreRefusedByName) {
  auto refused = [](const std::string& text, const std::string& part) {
    const std::string e = ErrorOf(text);
    EXPECT_NE(e.find(part), std::string::npos) << "message: " << e;
  };
  // A missing period at one direction (the grid is incomplete).
  refused(Table(RollOnly, 8, 90), "no row for period 8 s at direction 90 deg");
  // Directions out of range.
  refused(std::string(kHeader) + "8,360,0,0,0,0,0,0,0,0,0,0,0,0\n",
          "direction = 360 deg: out of range; allowed: [0, 360) deg");
  refused(std::string(kHeader) + "8,-15,0,0,0,0,0,0,0,0,0,0,0,0\n", "direction = -15 deg");
  // A negative amplitude.
  refused(Table([](double p, double d) {
            return std::string(p == 8 && d == 60 ? "0,0,0,0,-0.5,0" : "0,0,0,0,1,0") +
                   ",0,0,0,0,0,0";
          }),
          "line 16: heave_amp = -0.5 m/m: out of range; allowed: [0, 100] m/m");
  refused(std::string(kHeader) + "8,0,0,0,0,0,0,0,nan,0,0,0,0,0\n", "roll_amp = \"nan\"");
  refused(std::string(kHeader) + "8,0,0,0,0,0,0,0,0,0,0,0,0\n", "13 fields; expected 14");
  refused(std::string(kHeader) + "8,0,0,0,0,0,0,0,0,0,0,0,0,0x\n", "yaw_phase = \"0x\"");
  refused("period,direction,heave_amp,heave_phase\n8,0,1,0\n", "header");
  refused(Table(RollOnly) + "8,30,0,0,0,0,0,0,2,30,0,0,0,0\n", "direction 30 deg given twice");
  // Half a circle: a symmetric vessel's table must still give both sides.
  std::ostringstream half;
  half << kHeader;
  for (double p : {4.0, 8.0}) {
    for (int d = 0; d <= 180; d += 30) half << p << "," << d << ",0,0,0,0,1,0,0,0,0,0,0,0\n";
  }
  refused(half.str(), "gap of 180 deg between 180 and 0 deg");
  refused(std::string(kHeader) + "8,0,0,0,0,0,1,0,0,0,0,0,0,0\n", "1 period(s)");
  // Reading refuses what is not a table file.
  try {
    RaoTable::Read("/dev/zero", "rao_file");
    ADD_FAILURE() << "read /dev/zero";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rao_file \"/dev/zero\""), std::string::npos) << e.what();
  }
}

TEST(VesselMotion, FileSeaAndMissingTableAreRefused) {
  SeaStateParams sp;
  sp.kind = SeaStateParams::Kind::kRegular;
  sp.amplitude = 0.2;
  sp.period = 8;
  const RaoTable table = ParseText(Table(RollOnly));
  ParamSet set(VesselMotionParams::Specs(), "ahc.vessel attribute ");
  set.Set("motion", "six_dof");
  try {
    VesselMotionParams::From(set);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rao_file = \"\": motion is six_dof"), std::string::npos);
  }
  EXPECT_THROW(set.Set("motion", "6dof"), ConfigError);
}

}  // namespace
}  // namespace ahc
