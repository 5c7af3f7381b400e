// ahc.cylinder inside MuJoCo: independent physical checks (issue: hydraulic servo-cylinder).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "src/app/metrics.h"
#include "src/app/model.h"
#include "src/app/params_cmd.h"
#include "src/core/hydraulics/hydraulics.h"
#include "tests/mujoco_test_util.h"

namespace ahc::app {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kScene = std::string(AHC_SOURCE_DIR) + "/models/ahc_scene.xml";
const std::string kRig = std::string(AHC_SOURCE_DIR) + "/tests/models/cylinder_rig.xml";
using Attrs = std::vector<std::pair<std::string, std::string>>;

struct Sim {
  ModelPtr model;
  DataPtr data;
  const mjModel* m() const { return model.get(); }
  mjData* d() const { return data.get(); }
  double Sensor(const char* name) const {
    return d()->sensordata[ahc::testing::SignalAdr(m(), name)];
  }
  const mjtNum* State() const { return d()->plugin_state; }  // the cylinder is the only stateful
  int Joint(const char* name) const { return mj_name2id(m(), mjOBJ_JOINT, name); }
  double& Ctrl() const { return d()->ctrl[m()->actuator_ctrladr[0]]; }
};

Sim Make(const std::string& path, Attrs cylinder = {}, Attrs sea = {}, double dt = 0) {
  std::vector<PluginOverride> o = {{"ahc.cylinder", cylinder}};
  // Open-loop plant tests: the scene's controller is switched off, ctrl is the valve command.
  if (path == kScene) o.push_back({"ahc.controller", {{"kind", "off"}}});
  if (!sea.empty()) o.push_back({"ahc.vessel", sea});
  Sim s;
  s.model = LoadModel(path, o);
  if (dt > 0) s.model->opt.timestep = dt;  // before mj_makeData: the plugin discretizes at init
  s.data.reset(mj_makeData(s.model.get()));
  return s;
}

CylinderParams Params(Attrs kv = {}) {
  ParamSet c(CylinderParams::Specs(), "");
  ParamSet f(LuGreParams::Specs(), "");
  for (auto& [k, v] : kv) (f.Has(k) ? f : c).Set(k, v);
  return CylinderParams::From(c, f);
}

TEST(Cylinder, StaticHoldBalancesRopeLoadAndWeight) {
  Sim s = Make(kScene, {}, {{"amplitude", "0"}});
  while (s.d()->time < 15.0) mj_step(s.m(), s.d());
  const CylinderParams p = Params();
  const double hydraulic = p.cap_area() * s.Sensor("p_cap") - p.rod_area() * s.Sensor("p_rod");
  const double rod_weight =
      s.m()->body_subtreemass[mj_name2id(s.m(), mjOBJ_BODY, "rod")] * -s.m()->opt.gravity[2];
  const double load = 2 * s.Sensor("cable_tension") + rod_weight;
  std::printf("static hold: A_cap p_cap - A_rod p_rod = %.1f N, 2T + m g = %.1f N (%.2e), "
              "p_cap = %.3f MPa, rod at %.3g m\n", hydraulic, load, hydraulic / load - 1,
              s.Sensor("p_cap") / 1e6, s.Sensor("piston_pos"));
  EXPECT_NEAR(hydraulic, load, 0.005 * load);
  EXPECT_NEAR(s.Sensor("cylinder_force"), hydraulic, 1e-6 * load);
  EXPECT_LT(std::abs(s.Sensor("piston_pos")), 1e-4);
}

// Independent steady state: orifice + continuity + force balance with the Stribeck friction,
// plain square-root orifices, solved by bisection on v.
double SteadyVelocity(const CylinderParams& p, double u, double load) {
  const double k = p.valve_coefficient(), ac = p.cap_area(), ar = p.rod_area();
  const double ps = p.supply_pressure, pt = p.tank_pressure;
  const auto& f = p.friction;
  auto residual = [&](double v) {
    const double qc = ac * v / (k * u), qr = ar * v / (k * u);
    const double pc = u > 0 ? ps - qc * qc : pt + qc * qc;
    const double pr = u > 0 ? pt + qr * qr : ps - qr * qr;
    const double friction = (v > 0 ? 1 : -1) * (f.coulomb + (f.stiction - f.coulomb) *
                                                std::exp(-std::pow(v / f.stribeck, 2))) +
                            f.sigma2 * v;
    return ac * pc - ar * pr - load - friction;
  };
  double lo = u > 0 ? 1e-9 : -2.0, hi = u > 0 ? 2.0 : -1e-9;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((residual(mid) > 0) == (residual(lo) > 0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Cylinder, SteadyVelocityMatchesOrificeAndContinuity) {
  const CylinderParams p = Params();
  for (double u : {0.2, 0.5, 1.0, -0.1, -0.3, -0.6}) {
    Sim s = Make(kRig);
    const double load = s.m()->body_mass[1] * -s.m()->opt.gravity[2];
    const int q = s.m()->jnt_qposadr[s.Joint("rod")];
    s.d()->qpos[q] = u > 0 ? -0.14 : 0.14;
    mj_forward(s.m(), s.d());
    s.Ctrl() = u;
    double sum = 0;
    int n = 0;
    while (std::abs(s.d()->qpos[q]) < 0.145 && s.d()->time < 30) {
      mj_step(s.m(), s.d());
      const double x = s.d()->qpos[q];
      if (u > 0 ? x > -0.02 && x < 0.05 : x < 0.02 && x > -0.05) {
        sum += s.d()->qvel[s.m()->jnt_dofadr[0]];
        ++n;
      }
    }
    ASSERT_GT(n, 100) << u;
    const double measured = sum / n, expected = SteadyVelocity(p, u, load);
    std::printf("u = %+.1f: steady velocity %.5f m/s, orifice + continuity %.5f m/s (%+.2f%%)\n",
                u, measured, expected, 100 * (measured / expected - 1));
    EXPECT_NEAR(measured, expected, 0.02 * std::abs(expected)) << u;
  }
}

TEST(Cylinder, HydraulicStiffnessSetsTheNaturalFrequency) {
  // Rigid load on the rod, valve centred, no friction: an oil-column spring.
  const Attrs no_friction = {{"friction_coulomb", "0"}, {"friction_static", "0"},
                             {"friction_sigma2", "0"}};
  Sim s = Make(kRig, no_friction);
  const CylinderParams p = Params(no_friction);
  const double mass = s.m()->body_mass[1];
  const double v_cap = p.dead_volume_cap + p.cap_area() * 0.15;
  const double v_rod = p.dead_volume_rod + p.rod_area() * 0.15;
  const double expected = std::sqrt(p.bulk_modulus *
                                    (p.cap_area() * p.cap_area() / v_cap +
                                     p.rod_area() * p.rod_area() / v_rod) / mass);
  s.d()->qvel[0] = 1e-3;
  const int q = s.m()->jnt_qposadr[0];
  std::vector<double> x;
  while (s.d()->time < 3.0) {
    mj_step(s.m(), s.d());
    x.push_back(s.d()->qpos[q]);
  }
  double mean = 0;
  for (double v : x) mean += v;
  mean /= x.size();
  int first = -1, last = -1, crossings = 0;
  for (size_t i = 1; i < x.size(); ++i) {
    if ((x[i - 1] - mean) * (x[i] - mean) < 0) {
      if (first < 0) first = i;
      last = i;
      ++crossings;
    }
  }
  const double measured = kPi * (crossings - 1) / ((last - first) * s.m()->opt.timestep);
  std::printf("hydraulic natural frequency: measured %.2f rad/s, "
              "sqrt(beta (A_cap^2/V_cap + A_rod^2/V_rod) / m) = %.2f rad/s\n", measured, expected);
  EXPECT_NEAR(measured, expected, 0.05 * expected);
}

TEST(Cylinder, MassIsConserved) {
  const Attrs leaky = {{"internal_leakage", "2e-12"}, {"external_leakage", "5e-13"}};
  Sim s = Make(kRig, leaky);
  const CylinderParams p = Params(leaky);
  const Cylinder cyl(p, -0.15, 0.15, s.m()->opt.timestep);
  const double dt = s.m()->opt.timestep;
  auto state = [&] {
    const mjtNum* st = s.State();
    return CylinderState{st[0], st[1], st[2], st[3], st[4]};
  };
  const int q = s.m()->jnt_qposadr[0];
  CylinderState prev = state();
  double x_prev = s.d()->qpos[q];
  ChamberFlows f_prev = cyl.Flows(prev, prev.p_cap, prev.p_rod, prev.spool);
  double net_cap = 0, net_rod = 0, comp_cap = 0, comp_rod = 0, swept = 0;
  const double x0 = x_prev;
  while (s.d()->time < 12.0) {
    s.Ctrl() = 0.4 * std::sin(2 * kPi * 0.4 * s.d()->time);
    mj_step(s.m(), s.d());
    const CylinderState now = state();
    const double x = s.d()->qpos[q];
    const ChamberFlows f = cyl.Flows(now, now.p_cap, now.p_rod, now.spool);
    // Flows in minus leakage out, trapezoid in time.
    net_cap += 0.5 * dt * ((f.valve_cap - f.internal - f.external_cap - f.relief_cap) +
                           (f_prev.valve_cap - f_prev.internal - f_prev.external_cap -
                            f_prev.relief_cap));
    net_rod += 0.5 * dt * ((f.valve_rod + f.internal - f.external_rod - f.relief_rod) +
                           (f_prev.valve_rod + f_prev.internal - f_prev.external_rod -
                            f_prev.relief_rod));
    // Compressibility: integral of V / beta dp.
    comp_cap += 0.5 * (cyl.CapVolume(x) + cyl.CapVolume(x_prev)) / p.bulk_modulus *
                (now.p_cap - prev.p_cap);
    comp_rod += 0.5 * (cyl.RodVolume(x) + cyl.RodVolume(x_prev)) / p.bulk_modulus *
                (now.p_rod - prev.p_rod);
    swept += p.cap_area() * std::abs(x - x_prev);
    prev = now;
    x_prev = x;
    f_prev = f;
  }
  const double dx = x_prev - x0;
  const double err_cap = net_cap - (p.cap_area() * dx + comp_cap);
  const double err_rod = net_rod - (-p.rod_area() * dx + comp_rod);
  std::printf("mass balance over 12 s: swept %.4g m^3; error cap %.3g, rod %.3g m^3 "
              "(%.3g%%, %.3g%% of swept)\n", swept, err_cap, err_rod, 100 * err_cap / swept,
              100 * err_rod / swept);
  EXPECT_GT(swept, 1e-4);
  EXPECT_LT(std::abs(err_cap), 1e-3 * swept);
  EXPECT_LT(std::abs(err_rod), 1e-3 * swept);
}

// Valve chirp 0.2 -> 2 Hz over 20 s on the still-sea scene, sampled every 10 ms.
std::vector<std::array<double, 3>> Chirp(double dt) {
  Sim s = Make(kScene, {}, {{"amplitude", "0"}}, dt);
  std::vector<std::array<double, 3>> out;
  const long steps = std::lround(20.0 / dt), every = std::lround(0.01 / dt);
  for (long i = 0; i < steps; ++i) {
    const double t = i * dt;
    s.Ctrl() = 0.15 * std::sin(2 * kPi * (0.2 * t + (2.0 - 0.2) * t * t / (2 * 20.0)));
    mj_step(s.m(), s.d());
    if (i % every == 0) out.push_back({s.Sensor("piston_pos"), s.Sensor("p_cap"), s.Sensor("p_rod")});
  }
  return out;
}

TEST(Numerics, ModelTimestepAgreesWithATenthOfIt) {
  const auto a = Chirp(1e-3), b = Chirp(1e-4);
  ASSERT_EQ(a.size(), b.size());
  for (int k = 0; k < 3; ++k) {
    double lo = INFINITY, hi = -INFINITY, err = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      lo = std::min(lo, b[i][k]);
      hi = std::max(hi, b[i][k]);
      err = std::max(err, std::abs(a[i][k] - b[i][k]));
    }
    const char* name[] = {"position", "p_cap", "p_rod"};
    std::printf("dt 1 ms vs 0.1 ms, %s: max difference %.3g (%.3f%% of its range %.3g)\n",
                name[k], err, 100 * err / (hi - lo), hi - lo);
    EXPECT_LT(err, 0.01 * (hi - lo)) << name[k];
  }
}

// The relief pressure of the scene's ahc.cylinder (its attribute, else the default).
double SceneRelief(const mjModel* m) {
  for (int i = 0; i < m->nplugin; ++i) {
    const char* v = mj_getPluginConfig(m, i, "relief_pressure");
    if (v && *v) return std::stod(v);
  }
  return Params().relief_pressure;
}

TEST(Numerics, BangBangValveStaysBoundedAndFinite) {
  Sim s = Make(kScene, {}, {{"amplitude", "0"}});
  const CylinderParams p = Params();
  double p_min = INFINITY, p_max = -INFINITY;
  bool finite = true;
  while (s.d()->time < 60.0) {
    s.Ctrl() = std::fmod(s.d()->time, 0.02) < 0.01 ? 1.0 : -1.0;
    mj_step(s.m(), s.d());
    for (const char* n : {"p_cap", "p_rod"}) {
      p_min = std::min(p_min, s.Sensor(n));
      p_max = std::max(p_max, s.Sensor(n));
    }
    for (int i = 0; i < s.m()->nq; ++i) finite &= std::isfinite(s.d()->qpos[i]);
    for (int i = 0; i < s.m()->nsensordata; ++i) finite &= std::isfinite(s.d()->sensordata[i]);
  }
  const double relief = SceneRelief(s.m());
  std::printf("bang-bang 50 Hz, 60 s: pressures in [%.3f, %.3f] MPa (supply %.1f MPa, reliefs "
              "%.1f MPa)\n", p_min / 1e6, p_max / 1e6, p.supply_pressure / 1e6, relief / 1e6);
  EXPECT_TRUE(finite);
  EXPECT_GE(p_min, 0.0);
  EXPECT_LE(p_max, 1.02 * relief);  // the port reliefs bound what a stalled rod sees
}

TEST(Cylinder, OpenValveRunsIntoTheEndStopsAndIsCounted) {
  Sim s = Make(kScene, {}, {{"amplitude", "0"}});
  Metrics metrics(s.m(), 0.0);
  double x_max = -INFINITY, x_min = INFINITY, p_max = 0;
  while (s.d()->time < 8.0) {
    const double t = s.d()->time;
    s.Ctrl() = t < 4.0 ? 1.0 : -1.0;
    mj_step(s.m(), s.d());
    metrics.Add(t, s.d()->sensordata);
    x_max = std::max(x_max, s.Sensor("piston_pos"));
    x_min = std::min(x_min, s.Sensor("piston_pos"));
    p_max = std::max({p_max, s.Sensor("p_cap"), s.Sensor("p_rod")});
  }
  const auto j = metrics.Finish();
  std::printf("end stops: rod in [%.4f, %.4f] m (stroke +-0.15), max pressure %.2f MPa, "
              "endstop_hits %d\n", x_min, x_max, p_max / 1e6, j["endstop_hits"].get<int>());
  EXPECT_GT(x_max, 0.1495);
  EXPECT_LT(x_max, 0.155);
  EXPECT_LT(x_min, -0.1495);
  EXPECT_GT(x_min, -0.155);
  EXPECT_LE(p_max, 1.02 * SceneRelief(s.m()));
  EXPECT_EQ(j["endstop_hits"], 2);
}

std::string LoadError(const std::string& key, const std::string& value) {
  try {
    Make(kScene, {{key, value}});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Cylinder, BadConfigIsRefusedAtLoad) {
  EXPECT_EQ(LoadError("bulk_modulus", "1.4e9"), "");
  const std::string beta = LoadError("bulk_modulus", "-1e9");
  EXPECT_NE(beta.find("ahc.cylinder attribute bulk_modulus = \"-1e9\": out of range"),
            std::string::npos) << beta;
  const std::string rod = LoadError("rod_diameter", "0.12");
  EXPECT_NE(rod.find("rod_diameter = 0.12 m: must be smaller than bore_diameter"),
            std::string::npos) << rod;
  const std::string supply = LoadError("supply_pressure", "2e5");
  EXPECT_NE(supply.find("supply_pressure = 200000 Pa: must exceed tank_pressure"),
            std::string::npos) << supply;
  const std::string malformed = LoadError("bore_diameter", "0.09m");
  EXPECT_NE(malformed.find("bore_diameter = \"0.09m\": not a number"), std::string::npos)
      << malformed;
}

TEST(Cylinder, ParamsCommandListsThePlant) {
  const nlohmann::json all = ResolvedParams(kScene);
  ASSERT_TRUE(all.contains("cylinder"));
  EXPECT_EQ(all["cylinder"]["plugin"], "ahc.cylinder");
  const nlohmann::json& j = all["cylinder"]["attributes"];
  for (const char* key : {"bore_diameter", "rod_diameter", "supply_pressure", "tank_pressure",
                          "bulk_modulus", "friction_sigma0"}) {
    ASSERT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["bore_diameter"]["value"], 0.09);
  EXPECT_EQ(j["bore_diameter"]["unit"], "m");
  EXPECT_EQ(j["supply_pressure"]["value"], 21e6);
  EXPECT_EQ(j["bulk_modulus"]["unit"], "Pa");
}

}  // namespace
}  // namespace ahc::app
