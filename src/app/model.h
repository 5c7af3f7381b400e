// Loading the plugin library and the MJCF scene, with scenario overrides applied to the
// plugin config.
#ifndef AHC_APP_MODEL_H_
#define AHC_APP_MODEL_H_

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

#include "src/core/sea/hydrodynamics.h"
#include "src/core/sea/water.h"

namespace ahc::app {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Nothing here is a path compiled in: a build's bin/ and lib/ move together (relocatable).
// $AHC_PLUGIN_LIB, else <dir of this executable>/../lib/libahc_plugin.so.
std::string PluginLibraryPath();
// The folder with models/, scripts/ and python/: $AHC_DATA_DIR, else the source tree a build
// folder sits in (<exe>/../..), else <exe>/../share/ahc.
std::string DataDir();
// $AHC_PYTHON, else DataDir()/.venv/bin/python where it exists, else python3 on PATH.
std::string PythonPath();
// Runs args[0] (looked up on PATH) with the rest as its arguments and waits: its exit status, or
// -1 where it could not start or did not exit.
int RunProgram(std::vector<std::string> args);
// Starts args[0] (looked up on PATH) with *input connected to its standard input (a socket:
// writing to it after the program exits fails with EPIPE and raises no SIGPIPE; close it for
// end of input). Returns its pid, or -1 where it could not start.
int SpawnWithInput(std::vector<std::string> args, int* input);
// Waits for a SpawnWithInput program: its exit status, or -1 where it did not exit.
int WaitProgram(int pid);
// Loads libahc_plugin.so once per process. Throws ConfigError if it cannot be found.
void LoadPlugins();
// What the plugin library derived at load for plugin instance i (plugin/register.cc's
// ahc_derived_attributes: the attributes given as 0, and derived-only figures): key -> value.
// Throws ConfigError with the plugin's message.
std::map<std::string, double> DerivedAttributes(const mjModel* m, int i);

// Config overrides for the instances of one plugin: (attribute, value). The pseudo-plugin
// kPayloadOverride edits the payload instead: ("mass", kg) sets the mass of the body the rope ends
// at (scenario key payload.mass).
inline constexpr char kPayloadOverride[] = "payload";
// kRopeLengthOverride: ("length", m) moves the payload (the body of the ahc.rope's hook site, a
// child of worldbody) to where it hangs at rest on that paid-out length (scenario key
// rope.length); applied after every other override.
inline constexpr char kRopeLengthOverride[] = "rope.length";
struct PluginOverride {
  std::string plugin;  // e.g. "ahc.vessel"
  std::vector<std::pair<std::string, std::string>> attributes;
};

// Reads the MJCF, sets <config> entries of the named plugins' instances, makes relative asset
// and include paths absolute, and compiles. If resolved_xml is given, it receives the edited
// MJCF (the exact model that ran). Throws ConfigError with MuJoCo's message.
ModelPtr LoadModel(const std::string& path, const std::vector<PluginOverride>& overrides = {},
                   std::string* resolved_xml = nullptr);

// A resolved MJCF (LoadModel's) with its asset folders and includes relative to dir: the run
// folder's model.xml.
// Refuses an output folder (`flag`: "--out") that is the folder of one of `inputs` (label, path):
// the files written there (model.xml, timeseries.csv, plan.json, ...) could overwrite the input.
void RequireOutputApartFromInputs(
    const std::string& out_dir, const std::string& flag,
    const std::vector<std::pair<std::string, std::string>>& inputs);

std::string RelativeXml(const std::string& xml, const std::string& dir);
// The files a resolved MJCF (LoadModel's) reads as it loads: its plugins' file attributes (heave
// records, RAO tables) and its assets' files, sorted.
std::vector<std::string> ModelFiles(const std::string& resolved_xml);

// The model's ahc.water, read from its config (as the plugins read it).
struct SceneWater {
  bool present = false;
  WaterParams water;
  PayloadHydroParams payload;
  int payload_body = -1;
  // The payload's weight in water [N] and heave added mass [kg] with its centre at z (still
  // water), for a payload of `mass`; in air without water.
  double WeightIn(double mass, double g, double centre_z) const;
  double AddedMassAt(double centre_z) const;
};
SceneWater ReadSceneWater(const mjModel* m);

}  // namespace ahc::app

#endif  // AHC_APP_MODEL_H_
