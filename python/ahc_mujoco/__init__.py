"""ahc_mujoco: the Python side of the AHC project.

    import ahc_mujoco
    model = ahc_mujoco.load_model("models/ahc_scene.xml")      # a plain mujoco.MjModel
    metrics, series = ahc_mujoco.run("models/scenarios/jonswap.yaml", duration=120,
                                     sea__hs=1.5)              # sea__hs: the key sea.hs

The plugin library (build/lib/libahc_plugin.so, or $AHC_PLUGIN_LIB) is loaded once per process:
by `import mujoco` itself, through this package's `mujoco.plugins` entry point, or by
load_plugin(); loading again is a no-op, so the stock viewer, `ahc view` and scripts never
register the plugins twice. ray_campaign is the Ray engine of `ahc campaign --engine ray`.
"""
import json
import os
import subprocess
import tempfile

_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_loaded = None  # the library path once loaded


def project_root():
    """The source tree this package belongs to (models/, scripts/, build/)."""
    return os.environ.get("AHC_DATA_DIR") or _ROOT


def plugin_path():
    """$AHC_PLUGIN_LIB, else build/lib/libahc_plugin.so of the project."""
    return os.environ.get("AHC_PLUGIN_LIB") or os.path.join(_ROOT, "build", "lib",
                                                            "libahc_plugin.so")


def ahc_binary():
    """$AHC_BIN, else build/bin/ahc of the project."""
    return os.environ.get("AHC_BIN") or os.path.join(_ROOT, "build", "bin", "ahc")


def _registered(mujoco):
    try:
        mujoco.MjModel.from_xml_string(
            '<mujoco><extension><plugin plugin="ahc.vessel"/></extension></mujoco>')
        return True
    except ValueError:
        return False


def load_plugin():
    """Loads the AHC plugin library unless its plugins are registered already; returns its path.
    Raises FileNotFoundError (with what to do) when the library is not built."""
    global _loaded
    import mujoco
    if _loaded or _registered(mujoco):
        _loaded = _loaded or "registered"
        return _loaded
    path = plugin_path()
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: the AHC plugin library is not built (run scripts/build, "
                                "or set AHC_PLUGIN_LIB)")
    mujoco.mj_loadPluginLibrary(path)
    _loaded = path
    return path


def _entry_point():
    """Called by `import mujoco` (entry point group mujoco.plugins): loads the plugins where the
    library is built, and stays quiet where it is not yet."""
    try:
        load_plugin()
    except FileNotFoundError:
        pass


def _empty_means_default(plugin, key):
    """The plugin library's own answer (its declarations): is "" this attribute's default?"""
    import ctypes
    lib = ctypes.CDLL(plugin_path())
    return bool(lib.ahc_empty_means_default(plugin.encode(), key.encode()))


def load_model(path):
    """A mujoco.MjModel of an MJCF that uses the AHC plugins.

    Checked as `ahc run` checks it: an AHC plugin attribute given an empty value is refused
    (MuJoCo would compile it as the default), and a relative `file` attribute resolves against
    the model's folder, as MuJoCo's own file attributes do."""
    import mujoco
    load_plugin()
    path = os.fspath(path)
    spec = mujoco.MjSpec.from_file(path)
    folder = os.path.dirname(os.path.abspath(path))
    for plugin in spec.plugins:
        if not plugin.plugin_name.startswith("ahc."):
            continue
        config = dict(plugin.config)
        for key, value in config.items():
            if value == "" and not _empty_means_default(plugin.plugin_name, key):
                raise ValueError(
                    f'model "{path}": {plugin.plugin_name} instance "{plugin.name}" attribute '
                    f"'{key}' = \"\": an empty value would silently be the default; give a value "
                    "or leave the key out")
        # Attributes that name a file (a heave record, an RAO table): against the model's folder.
        changed = False
        for key in ("file", "rao_file"):
            if config.get(key) and not os.path.isabs(config[key]):
                config[key] = os.path.normpath(os.path.join(folder, config[key]))
                changed = True
        if changed:
            plugin.config = config
    return spec.compile()


def _key(name):
    return name.replace("__", ".")


class SimulationError(RuntimeError):
    """`ahc run` exit 3: the run left what the scene can physically do (or MuJoCo reset a
    non-finite state). `failure` is metrics.json's {quantity, time, value, limit, unit, message}
    (None where the run wrote none)."""

    def __init__(self, message, failure=None):
        super().__init__(message)
        self.failure = failure


def _failure(out):
    try:
        with open(os.path.join(out, "metrics.json")) as f:
            return json.load(f).get("failure")
    except (OSError, ValueError):
        return None


def run(scenario, out=None, render=False, overrides=None, **keys):
    """Runs a scenario headless with `ahc run`; returns (metrics dict, time series DataFrame).

    Scenario keys go as keyword arguments with __ for the dot (sea__hs=2 is sea.hs=2) or in
    `overrides` ({"sea.hs": 2}). `out`: the run folder (default: a temporary one, removed).
    Bad keys raise ValueError with ahc's message (the key, the value, the allowed range); a run
    that leaves what the scene can physically do raises SimulationError (its `failure`)."""
    import pandas
    sets = dict(overrides or {})
    sets.update({_key(k): v for k, v in keys.items()})
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix="ahc_run_")
        out = tmp.name
    args = [ahc_binary(), "run", os.fspath(scenario), "--out", os.fspath(out)]
    if not render:
        args.append("--no-render")
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    p = subprocess.run(args, capture_output=True, text=True)
    try:
        if p.returncode != 0:
            message = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else p.stdout
            message = f"ahc run {scenario}: {message}"
            if p.returncode == 3:
                raise SimulationError(message, _failure(out))
            raise ValueError(message)
        with open(os.path.join(out, "metrics.json")) as f:
            metrics = json.load(f)
        series = pandas.read_csv(os.path.join(out, "timeseries.csv"))
    finally:
        if tmp is not None:
            tmp.cleanup()
    return metrics, series
