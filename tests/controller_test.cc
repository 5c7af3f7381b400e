// The VS controller closing the loop in the scene (issue: state-constrained VS controller).
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "src/app/metrics.h"
#include "src/app/model.h"
#include "src/core/control/controller.h"
#include "tests/mujoco_test_util.h"

namespace ahc::app {
namespace {

const std::string kScene = std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml";
using Attrs = std::vector<std::pair<std::string, std::string>>;

struct Result {
  nlohmann::json metrics;
  std::set<int> modes;
  int resumed = 0;  // bound -> tracking handovers
  double valve_gain = 0;  // the controller's valve-gain estimate at the end
};

Result Simulate(Attrs sea, Attrs controller, double duration, Attrs plant = {},
           std::function<void(mjData*)> each = nullptr, Attrs payload = {},
           double settle = 20.0) {
  ModelPtr model = LoadModel(kScene, {{"ahc.vessel", sea}, {"ahc.controller", controller},
                                      {"ahc.cylinder", plant}, {kPayloadOverride, payload}});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  Metrics metrics(m, settle);
  const int mode_adr = ahc::testing::SignalAdr(m, "ctrl_mode");
  Result r;
  int last = 0;
  while (d->time < duration) {
    const double t = d->time;
    if (each) each(d);
    mj_step(m, d);
    metrics.Add(t, d->sensordata);
    const int mode = static_cast<int>(d->sensordata[mode_adr]);
    if (t >= 20.0) {
      r.modes.insert(mode);
      if (mode == kTracking && last != kTracking && last != kOffMode) ++r.resumed;
    }
    last = mode;
  }
  r.metrics = metrics.Finish();
  r.valve_gain = d->sensordata[ahc::testing::SignalAdr(m, "valve_gain_est")];
  return r;
}

const Attrs kRegular = {{"kind", "regular"}, {"amplitude", "0.2"}, {"period", "8"}};
const Attrs kOverRange = {{"kind", "regular"}, {"amplitude", "0.4"}, {"period", "8"}};
const Attrs kJonswap = {{"kind", "irregular"}, {"hs", "1.0"}, {"tp", "7"}, {"gamma", "3.3"},
                        {"seed", "1"}};

// Bounds held, no end-stop hit (every kind that has bounds).
void ExpectBoundsHeld(const Result& r, const char* what) {
  const auto& j = r.metrics;
  std::printf("%s: x in [%.4f, %.4f] m, v in [%.4f, %.4f] m/s, hits %d, reduction %.4f\n", what,
              j["piston_position_min"].get<double>(), j["piston_position_max"].get<double>(),
              j["piston_velocity_min"].get<double>(), j["piston_velocity_max"].get<double>(),
              j["endstop_hits"].get<int>(), j["heave_reduction"].get<double>());
  EXPECT_EQ(j["endstop_hits"], 0) << what;
  EXPECT_LE(std::abs(j["piston_position_min"].get<double>()), 1.04 * 0.12) << what;
  EXPECT_LE(std::abs(j["piston_position_max"].get<double>()), 1.04 * 0.12) << what;
  EXPECT_LE(std::abs(j["piston_velocity_min"].get<double>()), 1.05 * 0.09) << what;
  EXPECT_LE(std::abs(j["piston_velocity_max"].get<double>()), 1.05 * 0.09) << what;
}

// The paper's law as published: rides the bounds with its bound controllers and hands back.
void ExpectWithinBounds(const Result& r, const char* what) {
  const auto& j = r.metrics;
  std::printf("%s: x in [%.4f, %.4f] m, v in [%.4f, %.4f] m/s, hits %d, handovers %d\n", what,
              j["piston_position_min"].get<double>(), j["piston_position_max"].get<double>(),
              j["piston_velocity_min"].get<double>(), j["piston_velocity_max"].get<double>(),
              j["endstop_hits"].get<int>(), r.resumed);
  EXPECT_EQ(j["endstop_hits"], 0) << what;
  EXPECT_LE(std::abs(j["piston_position_min"].get<double>()), 1.04 * 0.12) << what;
  EXPECT_LE(std::abs(j["piston_position_max"].get<double>()), 1.04 * 0.12) << what;
  EXPECT_LE(std::abs(j["piston_velocity_min"].get<double>()), 1.05 * 0.09) << what;
  EXPECT_LE(std::abs(j["piston_velocity_max"].get<double>()), 1.05 * 0.09) << what;
  EXPECT_TRUE(r.modes.count(kPositionUpper) && r.modes.count(kPositionLower)) << what;
  EXPECT_GE(r.resumed, 4) << what;  // resumes tracking each time the motion is feasible again
}

TEST(Controller, InRangeResidualIsWithinFiveMillimetres) {
  const Result r = Simulate(kRegular, {{"kind", "vs"}}, 60);
  const double peak = r.metrics["payload_heave_peak"];
  std::printf("in range (0.2 m, 8 s), true heave: payload peak %.2f mm, reduction %.4f\n",
              1e3 * peak, r.metrics["heave_reduction"].get<double>());
  EXPECT_LE(peak, 5e-3);
  EXPECT_EQ(r.modes, std::set<int>{kTracking});  // feasible: it never needs a bound
}

TEST(Controller, OverRangeRidesTheBoundsWhereBacksteppingHitsTheStops) {
  const Result vs = Simulate(kOverRange, {{"kind", "vs_published"}}, 60);
  const auto& j = vs.metrics;
  std::printf("over range (0.4 m, 8 s), vs: x in [%.4f, %.4f] m, v in [%.4f, %.4f] m/s, "
              "hits %d, bound->tracking handovers %d\n",
              j["piston_position_min"].get<double>(), j["piston_position_max"].get<double>(),
              j["piston_velocity_min"].get<double>(), j["piston_velocity_max"].get<double>(),
              j["endstop_hits"].get<int>(), vs.resumed);
  EXPECT_EQ(j["endstop_hits"], 0);
  EXPECT_LE(std::abs(j["piston_position_min"].get<double>()), 1.04 * 0.12);
  EXPECT_LE(std::abs(j["piston_position_max"].get<double>()), 1.04 * 0.12);
  EXPECT_LE(std::abs(j["piston_velocity_min"].get<double>()), 1.05 * 0.09);
  EXPECT_LE(std::abs(j["piston_velocity_max"].get<double>()), 1.05 * 0.09);
  EXPECT_TRUE(vs.modes.count(kPositionUpper) && vs.modes.count(kPositionLower));
  EXPECT_GE(vs.resumed, 4);  // resumes tracking every time the motion is feasible again
  // The default (VS on the planned reference): the plan keeps inside the bounds, so the bound
  // controllers never take over, and it compensates more.
  const Result planned = Simulate(kOverRange, {{"kind", "vs"}}, 60);
  ExpectBoundsHeld(planned, "over range (0.4 m, 8 s), vs (planned)");
  EXPECT_EQ(planned.modes, std::set<int>{kTracking});
  EXPECT_GT(planned.metrics["heave_reduction"].get<double>(),
            vs.metrics["heave_reduction"].get<double>());

  const Result bs = Simulate(kOverRange, {{"kind", "backstepping"}}, 60);
  std::printf("over range, backstepping: hits %d, x in [%.4f, %.4f] m\n",
              bs.metrics["endstop_hits"].get<int>(),
              bs.metrics["piston_position_min"].get<double>(),
              bs.metrics["piston_position_max"].get<double>());
  EXPECT_GE(bs.metrics["endstop_hits"].get<int>(), 4);
}

TEST(Controller, JonswapOverRangeRidesTheBoundsWhereBacksteppingHitsTheStops) {
  const Result published = Simulate(kJonswap, {{"kind", "vs_published"}}, 1200);
  ExpectWithinBounds(published, "JONSWAP Hs 1 m, Tp 7 s, vs_published");
  const Result planned = Simulate(kJonswap, {{"kind", "vs"}}, 1200);
  ExpectBoundsHeld(planned, "JONSWAP Hs 1 m, Tp 7 s, vs (planned)");
  EXPECT_GT(planned.metrics["heave_reduction"].get<double>(),
            2 * published.metrics["heave_reduction"].get<double>());
  const Result bs = Simulate(kJonswap, {{"kind", "backstepping"}}, 1200);
  std::printf("JONSWAP, backstepping: hits %d\n", bs.metrics["endstop_hits"].get<int>());
  EXPECT_GE(bs.metrics["endstop_hits"].get<int>(), 1);
}

TEST(Controller, NominalMismatchOfTwentyPercent) {
  // The plant leaks; the controller's nominal m_eq, bulk modulus and leakage are all 20% off.
  const Attrs plant = {{"internal_leakage", "1e-13"}};
  for (const Attrs& mismatch : std::vector<Attrs>{
           {{"nominal_mass", "13120"}, {"nominal_bulk_modulus", "0.96e9"},
            {"nominal_internal_leakage", "0.8e-13"}},
           {{"nominal_mass", "19680"}, {"nominal_bulk_modulus", "1.44e9"},
            {"nominal_internal_leakage", "1.2e-13"}}}) {
    Attrs c = mismatch;
    c.push_back({"kind", "vs"});
    const Result in = Simulate(kRegular, c, 60, plant);
    std::printf("m_eq %s, beta %s, C_int %s: in-range peak %.2f mm\n", mismatch[0].second.c_str(),
                mismatch[1].second.c_str(), mismatch[2].second.c_str(),
                1e3 * in.metrics["payload_heave_peak"].get<double>());
    EXPECT_LE(in.metrics["payload_heave_peak"].get<double>(), 10e-3);
    ExpectBoundsHeld(Simulate(kOverRange, c, 60, plant), "  over range 0.4 m");
    const Result jon = Simulate(kJonswap, c, 1200, plant);
    std::printf("  JONSWAP: hits %d\n", jon.metrics["endstop_hits"].get<int>());
    EXPECT_EQ(jon.metrics["endstop_hits"], 0);
  }
}

TEST(Controller, FrictionObserverConvergesToThePlantFriction) {
  ModelPtr model = LoadModel(kScene, {{"ahc.vessel", kRegular}});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  auto adr = [&](const char* n) { return ahc::testing::SignalAdr(m, n); };
  const int est = adr("friction_est"), truth = adr("friction_force"), vel = adr("piston_vel");
  const double eps = 0.01, coulomb = 1500;  // the defaults of the scene's blocks
  double sum2 = 0;
  int n = 0;
  while (d->time < 60) {
    mj_step(m, d);
    if (d->time > 20 && std::abs(d->sensordata[vel]) > 5 * eps) {
      const double e = d->sensordata[est] - d->sensordata[truth];
      sum2 += e * e;
      ++n;
    }
  }
  const double rms = std::sqrt(sum2 / n);
  std::printf("friction observer: rms error %.1f N = %.2f%% of Coulomb (%d samples, |v| > 5 eps)\n",
              rms, 100 * rms / coulomb, n);
  EXPECT_GT(n, 1000);
  EXPECT_LT(rms, 0.15 * coulomb);
}

TEST(Controller, ObserverLowersTheRobustGainNeeded) {
  // Smallest rho on a grid that keeps the in-range residual within 5 mm.
  auto needed = [](const char* observer) {
    for (const char* rho : {"0.05", "0.1", "0.15", "0.2", "0.25", "0.3", "0.35", "0.4", "0.5",
                            "0.7", "1.0"}) {
      const Result r = Simulate(kRegular, {{"kind", "vs"}, {"observer", observer}, {"rho", rho}},
                                40);
      if (r.metrics["payload_heave_peak"].get<double>() <= 5e-3) return std::stod(rho);
    }
    return 1e9;
  };
  const double with = needed("on"), without = needed("off");
  std::printf("rho needed for <= 5 mm: %.2f m/s^2 with the observer, %.2f without\n", with,
              without);
  EXPECT_LT(with, without);
}

TEST(Controller, SliderSwitchesCompensationOff) {
  const Result off =
      Simulate(kRegular, {{"kind", "vs"}}, 40, {}, [](mjData* d) { d->ctrl[0] = -1; });
  EXPECT_EQ(off.modes, std::set<int>{kOffMode});
  EXPECT_NEAR(off.metrics["heave_reduction"].get<double>(), 0.0, 0.02);
}

std::string LoadError(Attrs controller) {
  try {
    LoadModel(kScene, {{"ahc.controller", controller}});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Controller, BadConfigIsRefusedWithANamedError) {
  const std::string bounds = LoadError({{"position_min", "0.2"}});
  EXPECT_NE(bounds.find("position_min = 0.2 m: must be below position_max"), std::string::npos)
      << bounds;
  const std::string gain = LoadError({{"k1", "-1"}});
  EXPECT_NE(gain.find("ahc.controller attribute k1 = \"-1\": out of range"), std::string::npos)
      << gain;
  const std::string period = LoadError({{"control_period", "0.0015"}});
  EXPECT_NE(period.find("control_period = 0.0015 s: must be a multiple of the model timestep"),
            std::string::npos) << period;
  const std::string stroke = LoadError({{"position_max", "0.2"}});
  EXPECT_NE(stroke.find("must lie within the mechanical stroke"), std::string::npos) << stroke;
  // A dimensionless pair: the values bare, no unit "1" after them.
  const std::string ratio = LoadError({{"valve_gain_min", "1"}, {"valve_gain_max", "1"}});
  EXPECT_NE(ratio.find("valve_gain_min = 1: must be below valve_gain_max = 1"),
            std::string::npos) << ratio;
}

// A refused load leaves nothing behind: a load of the scene after four refusals steps
// bit-identically to one before them, and its rope holds the payload's weight (a refusal inside the load-time scratch used to leave the
// thread believing it was still in it: placeholder rope lengths, 1.5 GN of tension).
TEST(Controller, ARefusedLoadLeavesLaterLoadsAsTheyWere) {
  auto run = [] {
    ModelPtr model = LoadModel(kScene, {});
    DataPtr data(mj_makeData(model.get()));
    return ahc::testing::Trajectory(model.get(), data.get(), 500);
  };
  const std::vector<double> before = run();
  for (const Attrs& bad : std::vector<Attrs>{{{"position_min", "0.2"}},
                                             {{"k1", "-1"}},
                                             {{"control_period", "0.0015"}},
                                             {{"position_max", "0.2"}}}) {
    EXPECT_FALSE(LoadError(bad).empty());
  }
  EXPECT_EQ(run(), before);
  // And, whatever ran before this test: the rope holds the payload's weight at the start.
  ModelPtr model = LoadModel(kScene, {});
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mj_forward(m, data.get());
  const double weight = m->body_subtreemass[mj_name2id(m, mjOBJ_BODY, "payload")] * 9.81;
  const double tension = data->sensordata[ahc::testing::SignalAdr(m, "cable_tension")];
  EXPECT_NEAR(tension, weight, 0.01 * weight);
}

// Heavy seas (JONSWAP Hs 2, 4, 8 m at Tp 7, 9, 11 s; 10 minutes, true heave), the default against
// the uncompensated rod: Hs 2 and 4 give no end-stop hit; at every Hs the peak tension and the
// slack events are no more than uncompensated; every hit (if any) follows an overload (2T +
// m_rod g above what the cylinder holds at supply pressure). At Hs 8 the overload yield
// (yield_band) keeps the peak below the locked rod's: without it, +0.9 %.
void HeavySea(const char* hs, const char* tp, bool hits_allowed) {
  const Attrs sea = {{"kind", "irregular"}, {"hs", hs}, {"tp", tp}, {"seed", "1"}};
  const Result vs = Simulate(sea, {{"kind", "vs"}}, 600);
  const Result off = Simulate(sea, {{"kind", "off"}}, 600);
  const auto& a = vs.metrics;
  const auto& b = off.metrics;
  std::printf("JONSWAP Hs %s m Tp %s s: vs hits %d, overloads %d, hits after overload %d, "
              "peak tension %.0f N (uncompensated %.0f N, %+.2f %%), slack %d (%d), "
              "reduction %.4f\n", hs, tp, a["endstop_hits"].get<int>(),
              a["overload_events"].get<int>(), a["endstop_hits_after_overload"].get<int>(),
              a["cable_tension_max"].get<double>(), b["cable_tension_max"].get<double>(),
              100 * (a["cable_tension_max"].get<double>() / b["cable_tension_max"].get<double>() - 1),
              a["slack_events"].get<int>(), b["slack_events"].get<int>(),
              a["heave_reduction"].get<double>());
  if (!hits_allowed) {
    EXPECT_EQ(a["endstop_hits"], 0);
  }
  EXPECT_EQ(a["endstop_hits_after_overload"], a["endstop_hits"]);
  EXPECT_LE(a["slack_events"].get<int>(), b["slack_events"].get<int>());
  EXPECT_LE(a["cable_tension_max"].get<double>(), b["cable_tension_max"].get<double>());
}

TEST(Controller, HeavySeaHs2) { HeavySea("2", "7", false); }
TEST(Controller, HeavySeaHs4) { HeavySea("4", "9", false); }
TEST(Controller, HeavySeaHs8) { HeavySea("8", "11", true); }


// Amplitude of the tension's spectrum (per bin, one-sided) over [f_lo, f_hi], samples dt apart,
// by a plain DFT: the rope's axial ringing.
std::vector<std::pair<double, double>> Band(const std::vector<double>& x, double dt, double f_lo,
                                            double f_hi) {
  double mean = 0;
  for (double v : x) mean += v / x.size();
  const double df = 1.0 / (x.size() * dt);
  std::vector<std::pair<double, double>> out;
  for (double f = std::ceil(f_lo / df) * df; f <= f_hi; f += df) {
    double re = 0, im = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      re += (x[i] - mean) * std::cos(2 * M_PI * f * i * dt);
      im += (x[i] - mean) * std::sin(2 * M_PI * f * i * dt);
    }
    out.push_back({f, 2 * std::hypot(re, im) / x.size()});
  }
  return out;
}

// The zero-vibration shaper (rope_period derived from the rope and the payload): over range
// (JONSWAP Hs 4 m), the tension's content within 0.8..1.25 x the rope's axial mode is at most
// 0.6 of the unshaped plan's (the rest is the tracking loop's), and that mode's frequency, read
// off the unshaped run's spectrum, is the analytic one, 1 / (2 pi) sqrt(EA / (L0 m)) with L0 from the static stretch at the reference pose.
TEST(Controller, ShaperDoesNotRingTheRopesAxialMode) {
  ModelPtr scene = LoadModel(kScene, {});
  const mjModel* m = scene.get();
  DataPtr ref(mj_makeData(m));
  mj_forward(m, ref.get());
  const int tendon = mj_name2id(m, mjOBJ_TENDON, "cable");
  const double length = ref->ten_length[tendon];
  const double mass = m->body_subtreemass[mj_name2id(m, mjOBJ_BODY, "payload")];
  const double ea = 4e7;  // the scene's rope
  const double l0 = length * ea / (ea + mass * 9.81);
  const double f_rope = std::sqrt(ea / (l0 * mass)) / (2 * M_PI);
  const int adr = ahc::testing::SignalAdr(m, "cable_tension");
  const Attrs sea = {{"kind", "irregular"}, {"hs", "4"}, {"tp", "9"}, {"seed", "1"}};
  constexpr double kDt = 0.005;  // decimated from the 1 ms step
  auto ringing = [&](const char* shaper, double* f_peak) {
    std::vector<double> tension;
    int step = 0;
    Simulate(sea, {{"kind", "vs"}, {"shaper", shaper}}, 300, {}, [&](mjData* d) {
      if (d->time >= 60 && step++ % 5 == 0) tension.push_back(d->sensordata[adr]);
    });
    const auto band = Band(tension, kDt, 0.8 * f_rope, 1.25 * f_rope);
    double energy = 0, top = 0;
    for (const auto& [f, a] : band) {
      energy += a * a;
      if (a > top) top = a, *f_peak = f;
    }
    return std::sqrt(energy);
  };
  double f_on = 0, f_off = 0;
  const double on = ringing("on", &f_on), off = ringing("off", &f_off);
  std::printf("rope mode: analytic %.3f Hz, unshaped run's peak %.3f Hz; tension around it "
              "(%.2f..%.2f Hz): %.0f N shaped, %.0f N unshaped (x %.2f)\n",
              f_rope, f_off, 0.8 * f_rope, 1.25 * f_rope, on, off, on / off);
  EXPECT_NEAR(f_off, f_rope, 0.05 * f_rope);
  EXPECT_LE(on, 0.6 * off);
}

// Any payload the cylinder can hold, with payload.mass alone: 5 t in range (0.2 m / 8 s) and over
// range (JONSWAP Hs 1 m), everything else derived at load.
TEST(Controller, FiveTonnePayloadWithOnlyItsMassSet) {
  const Result in = Simulate(kRegular, {}, 60, {}, nullptr, {{"mass", "5000"}});
  std::printf("5 t, in range: reduction %.4f, peak %.2f mm, hits %d\n",
              in.metrics["heave_reduction"].get<double>(),
              1e3 * in.metrics["payload_heave_peak"].get<double>(),
              in.metrics["endstop_hits"].get<int>());
  EXPECT_EQ(in.metrics["endstop_hits"], 0);
  EXPECT_GE(in.metrics["heave_reduction"].get<double>(), 0.95);
  const Result over = Simulate(kJonswap, {}, 600, {}, nullptr, {{"mass", "5000"}});
  const auto& j = over.metrics;
  std::printf("5 t, JONSWAP Hs 1 m, Tp 7 s: x in [%.4f, %.4f] m, v in [%.4f, %.4f] m/s, hits %d, "
              "reduction %.4f\n", j["piston_position_min"].get<double>(),
              j["piston_position_max"].get<double>(), j["piston_velocity_min"].get<double>(),
              j["piston_velocity_max"].get<double>(), j["endstop_hits"].get<int>(),
              j["heave_reduction"].get<double>());
  EXPECT_EQ(j["endstop_hits"], 0);
}

// The plant's valve and supply off the controller's nominal ones (issue #32: the valve gain is the
// parameter the law is most sensitive to). Through the MRU (0.5 s, 2 mm, SMOPA) on the in-range
// regular sea and on JONSWAP Hs 1 / Tp 7: the valve-gain estimate finds the plant's ratio, no
// hit, in range the residual stays what the nominal plant gives. Beyond the fault bounds the law
// does not try: a named fault and the rod locked, no hit.
TEST(Controller, ValveGainAndSupplyOffNominalAreHeldOrFaultedNeverHit) {
  const Attrs mru = {{"kind", "vs"}, {"heave_source", "mru"}, {"mru_delay", "0.5"},
                     {"mru_noise", "0.002"}};
  const double q = 6.6667e-4;  // the nominal valve_rated_flow [m^3/s]
  struct Case {
    const char* name;
    Attrs plant;
    double gain;  // the flow ratio the plant's valve gives (at the same pressure drops)
  };
  auto flow = [&](double ratio) { return Attrs{{"valve_rated_flow", std::to_string(q * ratio)}}; };
  const std::vector<Case> held = {
      {"nominal", {}, 1.0},                  {"valve gain -25%", flow(0.75), 0.75}, {"valve gain -10%", flow(0.90), 0.90},
      {"valve gain +10%", flow(1.10), 1.10}, {"valve gain +25%", flow(1.25), 1.25},
      // The supply is measured: the estimate stays at 1.
      {"supply -15%", {{"supply_pressure", "17.85e6"}}, 1.0},
      {"supply +15%", {{"supply_pressure", "24.15e6"}, {"relief_pressure", "24.7e6"}}, 1.0}};
  std::printf("| plant | regular 0.2 m / 8 s: reduction, peak, estimate | JONSWAP Hs 1 / Tp 7: "
              "reduction, hits, estimate |\n|---|---|---|\n");
  for (const Case& c : held) {
    // After SMOPA's lock-on and the fade-in (40 s), as the MRU scenario scores it.
    const Result reg = Simulate(kRegular, mru, 200, c.plant, nullptr, {}, 60);
    const Result jon = Simulate(kJonswap, mru, 600, c.plant, nullptr, {}, 60);
    std::printf("| %s | %.4f, %.2f mm, %.4f | %.4f, %d, %.4f |\n", c.name,
                reg.metrics["heave_reduction"].get<double>(),
                1e3 * reg.metrics["payload_heave_peak"].get<double>(), reg.valve_gain,
                jon.metrics["heave_reduction"].get<double>(),
                jon.metrics["endstop_hits"].get<int>(), jon.valve_gain);
    EXPECT_NEAR(reg.valve_gain, c.gain, 0.02 * c.gain) << c.name;
    EXPECT_NEAR(jon.valve_gain, c.gain, 0.02 * c.gain) << c.name;
    ExpectBoundsHeld(reg, c.name);
    ExpectBoundsHeld(jon, c.name);
    EXPECT_EQ(reg.metrics["fault"], "none") << c.name;
    EXPECT_EQ(jon.metrics["fault"], "none") << c.name;
    EXPECT_GE(reg.metrics["heave_reduction"].get<double>(), 0.98) << c.name;
    EXPECT_LE(reg.metrics["payload_heave_peak"].get<double>(), 3.5e-3) << c.name;
  }
  // Beyond: the law would drive the rod unstable on its valve (x2: the flow the law feeds
  // forward for the rod's own motion doubled) or hold it on a valve of half its nominal (a 2 t
  // payload: the cylinder refuses 4 t on so small a valve at load).
  for (const Case& c : {Case{"valve gain x2", flow(2.0), 2.0},
                        Case{"valve gain -50%, 2 t", flow(0.5), 0.5}}) {
    const Attrs payload = c.gain < 1 ? Attrs{{"mass", "2000"}} : Attrs{};
    const Result jon = Simulate(kJonswap, mru, 300, c.plant, nullptr, payload, 60);
    std::printf("| %s | - | fault %s, hits %d, estimate %.4f |\n", c.name,
                jon.metrics["fault"].get<std::string>().c_str(),
                jon.metrics["endstop_hits"].get<int>(), jon.valve_gain);
    EXPECT_EQ(jon.metrics["fault"], "valve gain off") << c.name;
    EXPECT_EQ(jon.metrics["endstop_hits"], 0) << c.name;
  }
}

}  // namespace
}  // namespace ahc::app
