// Every run physical or failed (issue #31): the six-DOF vessel in beam seas, the payload's swing
// against the compound pendulum's analytic forced response, and the physical-sanity monitor
// ending runs pushed out of bounds by hand with exit 3 and the quantity named.
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "src/app/case.h"
#include "src/app/monitor.h"
#include "src/app/scenario.h"
#include "tests/mujoco_test_util.h"
#include "tests/test_util.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
const std::string kScenarios = std::string(AHC_SOURCE_DIR) + "/models/scenarios/";

// The reproducer: the rig on the six-DOF vessel, a beam sea of Hs 0.5 m through the MRU.
std::vector<std::string> BeamSea() {
  return {"sea.kind=irregular", "sea.hs=0.5", "sea.tp=8.5", "sea.seed=4242",
          "sea.direction=90",   "duration=120", "settle=20"};
}

std::vector<std::string> With(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// A sink that calls fn on every state (the tests' hands on the run).
class Hand : public Sink {
 public:
  explicit Hand(std::function<void(double, mjData*)> fn) : fn_(std::move(fn)) {}
  void Sample(long, double t, const mjData* d) override { fn_(t, const_cast<mjData*>(d)); }

 private:
  std::function<void(double, mjData*)> fn_;
};

// The failure a case's simulation ends with ("" quantity where it runs through).
Failure FailureOf(const Case& c, Sink* hand = nullptr) {
  std::vector<Sink*> sinks;
  if (hand) sinks.push_back(hand);
  try {
    c.Simulate(sinks);
  } catch (const SimulationError& e) {
    std::printf("failed as expected: %s\n", e.what());
    return e.failure();
  }
  return {};
}

double Mbl(const nlohmann::json& results) {
  return results["cable_tension_max"].get<double>() / results["mbl_utilisation"].get<double>();
}

// The beam sea, compensated and not: the payload swings as a pendulum and every figure is
// physical; the monitor's energy audit closes to within a small share of its tolerance.
TEST(Validity, BeamSeaOnTheSixDofVesselIsPhysical) {
  for (const char* kind : {"vs", "off"}) {
    const Case c(LoadScenario(kScenarios + "six_dof.yaml",
                              With(BeamSea(), {std::string("controller.kind=") + kind})));
    double wall = 0;
    const nlohmann::json r = SimulateResults(c, &wall);
        std::printf("controller %s: payload heave rms %.1f mm, swing max %.3f m (rms %.3f m), tension "
                "%.1f .. %.1f kN (DAF %.3f, %.3f of the MBL), hits %d, impacts %d; energy excess "
                "max %.2f J of %.0f J allowed, path jump max %.2g m\n",
                kind, 1e3 * r["payload_heave_rms"].get<double>(),
                r["payload_swing_max"].get<double>(), r["payload_swing_rms"].get<double>(),
                1e-3 * r["cable_tension_min"].get<double>(),
                1e-3 * r["cable_tension_max"].get<double>(),
                r["dynamic_amplification"].get<double>(), r["mbl_utilisation"].get<double>(),
                r["endstop_hits"].get<int>(), r["payload_impacts"].get<int>(),
                r["monitor_energy_excess_max"].get<double>(),
                r["monitor_energy_tolerance"].get<double>(),
                r["monitor_path_jump_max"].get<double>());
    EXPECT_LT(r["cable_tension_max"].get<double>(), Mbl(r));
    EXPECT_LT(r["dynamic_amplification"].get<double>(), 1.2);  // was 149698 before the fix
    EXPECT_GT(r["cable_tension_min"].get<double>(), 0.8 * r["cable_tension_static"].get<double>());
    EXPECT_LT(r["payload_swing_max"].get<double>(), 3.0);  // on 11.8 m of rope
    EXPECT_LT(r["payload_heave_rms"].get<double>(), 2 * r["vessel_heave_rms"].get<double>());
    EXPECT_EQ(r["endstop_hits"].get<int>(), 0);
    EXPECT_EQ(r["slack_events"].get<int>(), 0);
    EXPECT_LT(r["monitor_energy_ratio_max"].get<double>(), 0.1);
    EXPECT_LT(r["monitor_path_jump_max"].get<double>(), 1e-5);
  }
}

// The compound pendulum (rope l from the exit point to the hook, the body's centre a below the
// hook, mass m, inertia I about the swing axis) driven at its suspension point by u = U e^{iwt}:
//   [m g l - w^2 m l^2,  -w^2 m l a; -w^2 m l a,  m g a - w^2 (m a^2 + I)] [theta; phi]
//     = w^2 m U [l; a],   and the body's centre sways by U + l theta + a phi.
// Returns |sway / U| (the test's own solve, by Cramer's rule).
double PendulumSwayRatio(double l, double a, double m, double inertia, double g, double w) {
  const double w2 = w * w;
  const double k11 = m * g * l - w2 * m * l * l, k12 = -w2 * m * l * a;
  const double k22 = m * g * a - w2 * (m * a * a + inertia);
  const double f1 = w2 * m * l, f2 = w2 * m * a;  // per unit U
  const double det = k11 * k22 - k12 * k12;
  const double theta = (f1 * k22 - k12 * f2) / det, phi = (k11 * f2 - k12 * f1) / det;
  return std::abs(1 + l * theta + a * phi);
}

// The amplitude of x(t) at frequency w (least squares on cos, sin and a constant).
double Amplitude(const std::vector<double>& t, const std::vector<double>& x, double w) {
  double s[3][3] = {}, r[3] = {};
  for (size_t i = 0; i < t.size(); ++i) {
    const double b[3] = {std::cos(w * t[i]), std::sin(w * t[i]), 1.0};
    for (int j = 0; j < 3; ++j) {
      r[j] += b[j] * x[i];
      for (int k = 0; k < 3; ++k) s[j][k] += b[j] * b[k];
    }
  }
  // 3x3 solve (Gauss, no pivoting needed: the normal matrix is well conditioned here).
  for (int p = 0; p < 3; ++p) {
    for (int q = p + 1; q < 3; ++q) {
      const double f = s[q][p] / s[p][p];
      for (int k = 0; k < 3; ++k) s[q][k] -= f * s[p][k];
      r[q] -= f * r[p];
    }
  }
  double c[3];
  for (int p = 2; p >= 0; --p) {
    c[p] = r[p];
    for (int k = p + 1; k < 3; ++k) c[p] -= s[p][k] * c[k];
    c[p] /= s[p][p];
  }
  return std::hypot(c[0], c[1]);
}

struct SwayRun {
  double tip = 0, payload = 0, ratio = 0, expected = 0, swing_max = 0;
  nlohmann::json monitor;
};

// Compensation off, a regular beam sea of `period` ramped in over 100 s: the sway of the exit
// point (where the rope leaves the sheave) and of the payload's centre, at the wave frequency,
// over [from, duration]; and the analytic ratio for the rope as it hangs at t = 0.
SwayRun Sway(double period, double amplitude, double duration, double from) {
  const Case c(LoadScenario(
      kScenarios + "six_dof.yaml",
      {"controller.kind=off", "sea.kind=regular", "sea.amplitude=" + std::to_string(amplitude),
       "sea.period=" + std::to_string(period), "sea.direction=90", "sea.ramp=100",
       "duration=" + std::to_string(duration), "settle=" + std::to_string(from)}));
  const mjModel* m = c.model();
  const int exit = mj_name2id(m, mjOBJ_SITE, "sheave_exit");
  const int hook = mj_name2id(m, mjOBJ_SITE, "hook");
  const int body = mj_name2id(m, mjOBJ_BODY, "payload");
  std::vector<double> t, tip, payload;
  double l = 0, a = 0, swing = 0;
  Hand hand([&](double time, mjData* d) {
    if (time == 0) {
      l = std::hypot(d->site_xpos[3 * exit + 1] - d->site_xpos[3 * hook + 1],
                     d->site_xpos[3 * exit + 2] - d->site_xpos[3 * hook + 2]);
      a = d->site_xpos[3 * hook + 2] - d->xipos[3 * body + 2];
    }
    swing = std::max(swing, std::abs(d->xipos[3 * body + 1] - d->site_xpos[3 * exit + 1]));
    if (time < from) return;
    t.push_back(time);
    tip.push_back(d->site_xpos[3 * exit + 1]);
    payload.push_back(d->xipos[3 * body + 1]);
  });
  Sink* sinks[] = {&hand};
  SwayRun r;
  c.Simulate(sinks, &r.monitor);
  const double w = 2 * kPi / period;
  r.tip = Amplitude(t, tip, w);
  r.payload = Amplitude(t, payload, w);
  r.ratio = r.payload / r.tip;
  // The body's inertia about the world x axis (the swing's axis in a beam sea).
  r.expected = PendulumSwayRatio(l, a, m->body_mass[body], m->body_inertia[3 * body],
                                 mju_norm3(m->opt.gravity), w);
  r.swing_max = swing;
  return r;
}

// Below the swing's resonance (7.3 s on the rig) the payload sways as the compound pendulum
// driven at the exit point; at resonance the swing grows past that, stays bounded (the pendulum
// detunes as it grows: no damping in air but the rope's, which acts along it) and physical.
TEST(Validity, PayloadSwaysAsThePendulumDrivenAtItsSuspension) {
  double below = 0;  // the swing at 14 s, per m of wave
  for (double period : {14.0, 20.0}) {
    const SwayRun r = Sway(period, 0.3, 400, 150);
    std::printf("beam sea 0.3 m / %.0f s, compensation off: exit point sways %.4f m, payload "
                "%.4f m, ratio %.4f; the compound pendulum's %.4f (%+.2f %%)\n",
                period, r.tip, r.payload, r.ratio, r.expected, 100 * (r.ratio / r.expected - 1));
    EXPECT_GT(r.tip, 0.01);
    EXPECT_NEAR(r.ratio, r.expected, 0.05 * r.expected);
    if (period == 14.0) below = r.swing_max / 0.3;
  }
  const SwayRun at = Sway(7.3, 0.1, 400, 100);
  std::printf("0.1 m sea: swing max %.3f m at 14 s (scaled), %.3f m at the resonance (7.3 s); "
              "energy excess %.3g of its tolerance\n", 0.1 * below, at.swing_max,
              at.monitor["monitor_energy_ratio_max"].get<double>());
  EXPECT_GT(at.swing_max, 10 * 0.1 * below);
  EXPECT_LT(at.swing_max, 11.8);  // bounded: never past the rope's length
  EXPECT_LT(at.monitor["monitor_energy_ratio_max"].get<double>(), 0.1);
}

// Runs pushed out of what the scene can do, by hand: each ends in a SimulationError naming the
// quantity, its value and the limit.
TEST(Monitor, NamesTheQuantityOfAStatePushedOutOfBounds) {
  const std::vector<std::string> calm = {"sea.kind=regular", "sea.amplitude=0.2", "duration=20"};
  {  // the payload teleported 100 m outboard at t = 5 s
    const Case c(LoadScenario(kScenarios + "default.yaml", calm));
    const int q = c.model()->jnt_qposadr[mj_name2id(c.model(), mjOBJ_JOINT, "payload")];
    Hand hand([&](double t, mjData* d) {
      if (std::abs(t - 5) < 1e-9) d->qpos[q + 1] += 100;
    });
    const Failure f = FailureOf(c, &hand);
    EXPECT_NE(f.quantity.find("payload distance from the rope's start"), std::string::npos)
        << f.quantity;
    EXPECT_GT(f.value, 100);
    EXPECT_NEAR(f.time, 5.001, 1e-6);
  }
  {  // a tension forced above the breaking load: 1 MN pulling the payload down
    const Case c(LoadScenario(kScenarios + "default.yaml", calm));
    const int b = mj_name2id(c.model(), mjOBJ_BODY, "payload");
    Hand hand([&](double t, mjData* d) { d->xfrc_applied[6 * b + 2] = t >= 5 ? -1e6 : 0.0; });
    const Failure f = FailureOf(c, &hand);
    EXPECT_NE(f.quantity.find("rope tension"), std::string::npos) << f.quantity;
    EXPECT_EQ(f.unit, "N");
    EXPECT_NEAR(f.limit, 437467.08, 1.0);  // 0.01094 EA of the 40 MN rope
    EXPECT_GT(f.value, f.limit);
  }
}

// A rope far too stiff for the timestep is refused at load, by name (the plugins check the
// explicit stability limit of the rope's axial mode, and refuse a timestep changed after load);
// the energy audit is the net for what gets past such checks. Energy from nowhere by hand: the
// payload's velocity kicked up by 0.6 m/s at 5 s (720 J, no force) ends the run; a kick of
// 0.1 m/s (20 J, under the tolerance's 10 mm of lift) does not.
TEST(Monitor, RefusesAStiffRopeAndCatchesEnergyFromNowhere) {
  const fs::path dir = fs::path(::testing::TempDir()) / "stiff_rope";
  fs::create_directories(dir);
  std::string xml = testing::Slurp(std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml");
  const std::string ea = "<config key=\"ea\" value=\"4e7\"/>";
  ASSERT_NE(xml.find(ea), std::string::npos);
  xml.replace(xml.find(ea), ea.size(), "<config key=\"ea\" value=\"1e10\"/>");
  std::ofstream(dir / "stiff.xml") << xml;
  std::ofstream(dir / "stiff.yaml") << "model: stiff.xml\nduration: 2\n";
  const std::string refused =
      testing::ErrorOf([&] { Case(LoadScenario((dir / "stiff.yaml").string(), {})); });
  EXPECT_NE(refused.find("<option timestep> = 0.001 s is too large for ahc.cable's rope"),
            std::string::npos) << refused;
  const std::vector<std::string> calm = {"sea.kind=regular", "sea.amplitude=0.2", "duration=10"};
  for (double kick : {0.6, 0.1}) {
    const Case c(LoadScenario(kScenarios + "default.yaml", calm));
    const int v = c.model()->jnt_dofadr[mj_name2id(c.model(), mjOBJ_JOINT, "payload")];
    Hand hand([&](double t, mjData* d) {
      if (std::abs(t - 5) < 1e-9) d->qvel[v + 2] += kick;
    });
    const Failure f = FailureOf(c, &hand);
    if (kick < 0.5) {
      EXPECT_EQ(f.quantity, "") << f.message;
      continue;
    }
    EXPECT_NE(f.quantity.find("energy of the bodies hung off the vessel"), std::string::npos)
        << f.quantity;
    EXPECT_EQ(f.unit, "J");
    // The kick's energy: m v k + m k^2 / 2 on the heave velocity v it finds (|v| < 0.16 m/s).
    EXPECT_NEAR(f.value, 0.5 * 4000 * kick * kick, 4000 * 0.16 * kick);
    EXPECT_GT(f.value, f.limit);
    EXPECT_LT(f.time, 5.01);
  }
}

// The same through `ahc run`: a scene whose rope path flips (the rig's path before the fix:
// wrapped from the sheave straight to the hook) in the beam sea exits 3, names the rope
// path, and its metrics.json holds the failure and no figure that reads as a result; a campaign
// records the failure for that case and goes on with the next.
TEST(Monitor, AFailedRunExitsThreeAndWritesNoResult) {
  const fs::path dir = fs::path(std::string(AHC_BINARY_DIR)) / "test_out" / "monitor_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string xml = testing::Slurp(std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml");
  const std::string exit_line = "      <site site=\"sheave_exit\"/>\n";
  ASSERT_NE(xml.find(exit_line), std::string::npos);
  xml.erase(xml.find(exit_line), exit_line.size());
  // The copy with its RAO table, relative to it as beside the shipped scene.
  const fs::path model = dir / "wrap_flip.xml";
  std::ofstream(model) << xml;
  fs::copy(fs::path(AHC_SOURCE_DIR) / "models" / "rao", dir / "rao");
  std::string yaml = testing::Slurp(kScenarios + "six_dof.yaml");
  yaml.replace(yaml.find("../ahc_scene.xml"), 16, model.string());
  std::ofstream(dir / "flip.yaml") << yaml;
  const std::string ahc = std::string(AHC_BINARY_DIR) + "/bin/ahc";
  std::string sets, log;
  for (const std::string& s : BeamSea()) sets += " --set " + s;
  const int rc = testing::Shell(ahc + " run " + (dir / "flip.yaml").string() + " --out " +
                                (dir / "run").string() + " --no-render --no-report" + sets, &log);
  EXPECT_EQ(rc, 3) << log;
  EXPECT_NE(log.find("rope path length change in one step (tendon \"cable\")"),
            std::string::npos) << log;
  const nlohmann::json j = nlohmann::json::parse(testing::Slurp(dir / "run" / "metrics.json"));
  ASSERT_TRUE(j.contains("failure")) << j.dump(2);
  EXPECT_NEAR(j["failure"]["time"].get<double>(), 14.794, 0.01);
  EXPECT_EQ(j["failure"]["unit"], "m");
  for (const char* key : {"heave_reduction", "cable_tension_max", "payload_heave_rms",
                          "dynamic_amplification", "endstop_hits"}) {
    EXPECT_FALSE(j.contains(key)) << key;
  }
  // A campaign: the flipping case fails by name, the next one runs.
  std::ofstream(dir / "campaign.yaml")
      << "base:\n  scenario: flip.yaml\n  duration: 30\n  settle: 10\n  sea.kind: irregular\n"
         "  sea.hs: 0.5\n  sea.tp: 8.5\n  sea.seed: 4242\nsweep:\n  list:\n"
         "    - {sea.direction: 90}\n    - {sea.direction: 0, duration: 5, settle: 1}\n"
         "criteria:\n  hits: endstop_hits == 0\n";
  const int crc = testing::Shell(ahc + " campaign " + (dir / "campaign.yaml").string() +
                                 " --out " + (dir / "campaign").string(), &log);
  EXPECT_EQ(crc, 0) << log;
  const nlohmann::json first =
      nlohmann::json::parse(testing::Slurp(dir / "campaign" / "cases" / "00000.json"));
  const nlohmann::json second =
      nlohmann::json::parse(testing::Slurp(dir / "campaign" / "cases" / "00001.json"));
  ASSERT_TRUE(first.contains("failure")) << first.dump(2);
  EXPECT_NE(first["failure"]["quantity"].get<std::string>().find("rope path"), std::string::npos);
  EXPECT_TRUE(first["results"].is_null());
  EXPECT_EQ(second["error"], "");
  EXPECT_FALSE(second["results"].is_null());
}

// The deep scene on the six-DOF vessel in a beam sea (Hs 1 m, Tp 8 s, through the MRU), on 100 m
// and 1000 m of rope with mass in the water: physical at both depths, the swing held small by the
// water's drag on the rope and the payload.
TEST(Validity, DeepSceneInABeamSeaIsPhysicalAtTwoDepths) {
  for (const char* length : {"100", "1000"}) {
    const Case c(LoadScenario(kScenarios + "deep.yaml",
                              {"vessel.motion=six_dof", "sea.kind=irregular", "sea.hs=1",
                               "sea.tp=8", "sea.direction=90", "mru.delay=0.5", "mru.noise=0.002",
                               "mru.position=[-4.3, 0, 2.8]", std::string("rope.length=") + length,
                               "duration=60", "settle=30"}));
    double wall = 0;
    const nlohmann::json r = SimulateResults(c, &wall);
        std::printf("deep scene, %s m of rope, beam sea: swing max %.3f m, tension %.1f .. %.1f kN "
                "(%.3f of the MBL, DAF %.3f), hits %d, slack %d; energy excess %.3g of its "
                "tolerance, reach %.4f of the rope's\n", length,
                r["payload_swing_max"].get<double>(), 1e-3 * r["cable_tension_min"].get<double>(),
                1e-3 * r["cable_tension_max"].get<double>(), r["mbl_utilisation"].get<double>(),
                r["dynamic_amplification"].get<double>(), r["endstop_hits"].get<int>(),
                r["slack_events"].get<int>(), r["monitor_energy_ratio_max"].get<double>(),
                r["monitor_reach_ratio_max"].get<double>());
    EXPECT_LT(r["dynamic_amplification"].get<double>(), 1.3);
    EXPECT_EQ(r["slack_events"].get<int>(), 0);
    EXPECT_EQ(r["endstop_hits"].get<int>(), 0);
    EXPECT_LT(r["payload_swing_max"].get<double>(), 2.0);
    EXPECT_LT(r["monitor_energy_ratio_max"].get<double>(), 0.1);
    EXPECT_LT(r["monitor_reach_ratio_max"].get<double>(), 1.0);
  }
}

// A beam-sea run, reset and rerun, and in two threads: bit-identical (past the 14.8 s at which
// the rope path used to flip).
TEST(Validity, BeamSeaRunIsBitIdenticalOnResetAndInParallel) {
  const Case c(LoadScenario(kScenarios + "six_dof.yaml", BeamSea()));
  bool identical = false;
  testing::ResetAndParallel(c.model(), 16000, &identical);
  EXPECT_TRUE(identical);
}

}  // namespace
}  // namespace ahc::app
