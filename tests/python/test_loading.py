"""Plugin loading from Python (CTest python_plugin_loading): the stock route and idempotence.

- plain `import mujoco` opens the AHC scenes (the ahc_mujoco entry point, mujoco.plugins);
- ahc_mujoco.load_plugin() again, and mujoco.mj_loadPluginLibrary on the same library (what
  `ahc view` and older scripts do), register nothing twice;
- the scene steps as the stock viewer would step it (no window here), and the vessel moves.
"""
import os
import sys

import mujoco

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
scene = os.path.join(root, "models", "ahc_scene.xml")
deep = os.path.join(root, "models", "deep_scene.xml")

m = mujoco.MjModel.from_xml_path(scene)  # before ahc_mujoco is imported
print(f"plain import mujoco: {m.nplugin} plugin instances in ahc_scene.xml")
assert m.nplugin >= 5, m.nplugin

import ahc_mujoco  # noqa: E402

first = ahc_mujoco.load_plugin()
second = ahc_mujoco.load_plugin()
mujoco.mj_loadPluginLibrary(ahc_mujoco.plugin_path())  # the same file: dlopen's own handle
m2 = ahc_mujoco.load_model(deep)
print(f"load_plugin twice ({first!r}, {second!r}) and mj_loadPluginLibrary: deep scene with "
      f"{m2.nplugin} instances")
assert m2.nplugin >= 5

# What the stock viewer does before its window (python -m mujoco.viewer --mjcf PATH loads with
# MjModel.from_xml_path): step the scene; the vessel moves.
d = mujoco.MjData(m)
z0 = d.sensordata[m.sensor("crane_tip_z").adr[0]]
for _ in range(2000):
    mujoco.mj_step(m, d)
z1 = d.sensordata[m.sensor("crane_tip_z").adr[0]]
print(f"crane tip after 2 s: {z1 - z0:+.4f} m")
assert abs(z1 - z0) > 1e-3
sys.exit(0)
