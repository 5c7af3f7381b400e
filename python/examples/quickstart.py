"""The AHC model from Python: plain bindings, then a scenario run as a DataFrame.

    .venv/bin/python python/examples/quickstart.py

Run by CTest (python_example); it exits non-zero where a check fails.
"""
import os
import sys

import mujoco  # loads the AHC plugins itself (the ahc_mujoco entry point)

import ahc_mujoco

root = ahc_mujoco.project_root()
scene = os.path.join(root, "models", "ahc_scene.xml")

# 1. Plain bindings: the scene compiles and steps; the vessel heaves, the rod compensates.
model = mujoco.MjModel.from_xml_path(scene)
data = mujoco.MjData(model)
tip = model.sensor("crane_tip_z").adr[0]
hook = model.sensor("payload_z").adr[0]
tips, hooks = [], []
for _ in range(int(30.0 / model.opt.timestep)):
    mujoco.mj_step(model, data)
    if data.time > 20.0:
        tips.append(data.sensordata[tip])
        hooks.append(data.sensordata[hook])
tip_range = max(tips) - min(tips)
hook_range = max(hooks) - min(hooks)
print(f"plain bindings: crane tip moves {tip_range:.3f} m, payload {hook_range * 1e3:.1f} mm "
      f"(t 20-30 s)")

# 2. A scenario run: metrics and the time series.
metrics, series = ahc_mujoco.run(os.path.join(root, "models", "scenarios", "default.yaml"),
                                 duration=30, settle=10)
print(f"ahc_mujoco.run: {len(series)} rows, columns {list(series.columns)[:5]}..., "
      f"heave_reduction {metrics['heave_reduction']:.4f}")

# 3. A bad key is refused by name.
try:
    ahc_mujoco.run(os.path.join(root, "models", "scenarios", "default.yaml"), sea__hs="abc")
    refused = ""
except ValueError as e:
    refused = str(e)
print(f"refused: {refused}")

ok = (tip_range > 0.3 and hook_range < 0.05 and len(series) > 2900
      and metrics["heave_reduction"] > 0.9 and "sea.hs" in refused)
sys.exit(0 if ok else 1)
