"""Plugin loading from Python (CTest python_plugin_loading): the stock route and idempotence.

- plain `import mujoco` opens the AHC scenes (the ahc_mujoco entry point, mujoco.plugins);
- ahc_mujoco.load_plugin() again, and mujoco.mj_loadPluginLibrary on the same library (what
  `ahc view` and older scripts do), register nothing twice;
- the scene steps as the stock viewer would step it (no window here), and the vessel moves;
- a timestep changed after load is refused by name (mujoco.FatalError), not stepped on the old one;
- ahc_mujoco.load_model refuses an empty attribute value (MuJoCo would take the default) but
  takes an empty `controller` (its declared default: open loop).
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

# The plant, the control period and the stability checks are built for the load-time timestep.
m.opt.timestep = 0.0005
try:
    mujoco.mj_step(m, d)
    raise AssertionError("a changed timestep was stepped silently")
except mujoco.FatalError as e:
    print(f"timestep changed to 0.5 ms: {e}")
    assert "the model timestep is now 0.0005 s, but the plugins were built for the 0.001 s" in str(e)
m.opt.timestep = 0.001
fresh = ahc_mujoco.load_model(scene)  # a new model at a new timestep is the way
assert fresh.opt.timestep == 0.001

import re  # noqa: E402
import tempfile  # noqa: E402

xml = open(scene).read()
with tempfile.TemporaryDirectory() as tmp:
    empty = os.path.join(tmp, "empty.xml")
    open(empty, "w").write(xml.replace('key="k1" value="4"', 'key="k1" value=""'))
    try:
        ahc_mujoco.load_model(empty)
        raise AssertionError("an empty k1 was compiled as the default")
    except ValueError as e:
        print(f"empty k1: {e}")
        assert "attribute 'k1' = \"\": an empty value would silently be the default" in str(e)
    open_loop = os.path.join(tmp, "open.xml")
    text = re.sub(r'<plugin plugin="ahc.controller">.*?</plugin>', "", xml, flags=re.S)
    text = text.replace('<config key="controller" value="controller"/>',
                        '<config key="controller" value=""/>')
    open(open_loop, "w").write(text)
    assert ahc_mujoco.load_model(open_loop).nplugin == m.nplugin - 1
sys.exit(0)
