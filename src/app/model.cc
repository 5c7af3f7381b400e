#include "src/app/model.h"

#include <spawn.h>
#include <sys/socket.h>
#include <dlfcn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include <tinyxml2.h>

#include "plugin/attributes.h"
#include "plugin/config.h"
#include "src/core/base/params.h"
#include "src/core/rope/wire_rope.h"
#include "src/core/sea/hydrodynamics.h"
#include "src/core/sea/water.h"

extern char** environ;

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

void SetConfig(XMLElement* instance, const std::string& key, const std::string& value) {
  for (XMLElement* c = instance->FirstChildElement("config"); c;
       c = c->NextSiblingElement("config")) {
    const char* k = c->Attribute("key");
    if (k && key == k) {
      c->SetAttribute("value", value.c_str());
      return;
    }
  }
  XMLElement* c = instance->InsertNewChildElement("config");
  c->SetAttribute("key", key.c_str());
  c->SetAttribute("value", value.c_str());
}

void Absolutize(XMLElement* e, const char* attr, const fs::path& dir) {
  const char* v = e->Attribute(attr);
  if (v && fs::path(v).is_relative()) {
    e->SetAttribute(attr, (dir / v).lexically_normal().string().c_str());
  }
}

// Relative asset and include paths resolve against the model's folder wherever it is compiled.
// Plugin attributes that name a file (the vessel's heave record, its RAO table).
bool IsFileKey(const std::string& key) { return key == "file" || key == "rao_file"; }

void AbsolutizePaths(XMLElement* root, const fs::path& dir) {
  XMLElement* compiler = root->FirstChildElement("compiler");
  if (!compiler) compiler = root->InsertNewChildElement("compiler");
  for (const char* a : {"assetdir", "meshdir", "texturedir"}) {
    if (compiler->Attribute(a)) Absolutize(compiler, a, dir);
  }
  // An asset file (mesh, texture, hfield, skin) resolves against assetdir when compiled from a
  // string; a model without one gets no assetdir (its resolved XML names no path at all).
  bool files = false;
  for (std::vector<XMLElement*> todo{root}; !todo.empty() && !files;) {
    XMLElement* e = todo.back();
    todo.pop_back();
    files = std::string(e->Name()) != "include" && e->Attribute("file");
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) todo.push_back(c);
  }
  if (files && !compiler->Attribute("assetdir") && !compiler->Attribute("meshdir") &&
      !compiler->Attribute("texturedir")) {
    compiler->SetAttribute("assetdir", dir.string().c_str());
  }
  // <include file=...> anywhere in the tree; a plugin's `file` attribute (the vessel's heave
  // record) like MuJoCo's own file attributes: against the model's folder, not the working one.
  std::vector<XMLElement*> stack{root};
  while (!stack.empty()) {
    XMLElement* e = stack.back();
    stack.pop_back();
    if (std::string(e->Name()) == "include") Absolutize(e, "file", dir);
    const char* key = e->Attribute("key");
    if (std::string(e->Name()) == "config" && key && IsFileKey(key) &&
        e->Attribute("value") && e->Attribute("value")[0] != '\0') {
      Absolutize(e, "value", dir);
    }
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
  }
}

// Every <include file=...> replaced by the children of its file's <mujoco> (MuJoCo's own
// semantics: paths relative to the main model's folder), nested ones too: what follows edits and
// checks the whole model, wherever its plugins are declared.
void InlineIncludes(tinyxml2::XMLDocument& doc, XMLElement* root, const fs::path& dir,
                    const std::string& path) {
  std::vector<XMLElement*> todo{root};
  int inlined = 0;
  while (!todo.empty()) {
    XMLElement* e = todo.back();
    todo.pop_back();
    for (XMLElement* c = e->FirstChildElement(); c;) {
      XMLElement* next = c->NextSiblingElement();
      if (std::string(c->Name()) != "include") {
        todo.push_back(c);
        c = next;
        continue;
      }
      const char* file = c->Attribute("file");
      if (!file || !*file) FailConfig("model \"" + path + "\": an <include> without a file");
      if (++inlined > 1000) {
        FailConfig("model \"" + path + "\": more than 1000 <include>s (one that includes itself?)");
      }
      const fs::path f = fs::path(file).is_relative() ? dir / file : fs::path(file);
      RequireInputFile(f.string(), "model \"" + path + "\" <include file=\"" + file + "\">",
                       kMaxScenarioBytes);
      tinyxml2::XMLDocument inc;
      if (inc.LoadFile(f.c_str()) != tinyxml2::XML_SUCCESS || !inc.RootElement() ||
          std::string(inc.RootElement()->Name()) != "mujoco") {
        FailConfig("model \"" + path + "\" <include file=\"" + file + "\">: " +
                   (inc.Error() ? inc.ErrorStr() : "its root element is not <mujoco>"));
      }
      XMLNode* at = c;
      for (const XMLElement* k = inc.RootElement()->FirstChildElement(); k;
           k = k->NextSiblingElement()) {
        XMLNode* copy = k->DeepClone(&doc);
        e->InsertAfterChild(at, copy);
        at = copy;
      }
      // The copies are walked next (an include of theirs is inlined too).
      XMLElement* first = c->NextSiblingElement();
      e->DeleteChild(c);
      c = first;
    }
  }
}

// MuJoCo compiles an empty config value as if the key were absent (the default): a value the
// user meant to give is lost. Refused here, by plugin, instance and key.
void RejectEmptyConfig(XMLElement* root, const std::string& path) {
  for (std::vector<XMLElement*> todo{root}; !todo.empty();) {
    XMLElement* e = todo.back();
    todo.pop_back();
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) todo.push_back(c);
    const char* value = e->Attribute("value");
    if (std::string(e->Name()) != "config" || (value && value[0] != '\0')) continue;
    const XMLElement* owner = e->Parent() ? e->Parent()->ToElement() : nullptr;
    const XMLElement* plugin = owner;
    if (owner && std::string(owner->Name()) == "instance" && owner->Parent()) {
      plugin = owner->Parent()->ToElement();
    }
    const char* key = e->Attribute("key");
    const char* pname = plugin ? plugin->Attribute("plugin") : nullptr;
    const char* iname = owner ? owner->Attribute("name") : nullptr;
    // Where the declared default is itself empty ("controller": open loop), "" is that default.
    if (pname && key && plugin::EmptyMeansDefault(pname, key)) continue;
    FailConfig("model \"" + path + "\" line " + std::to_string(e->GetLineNum()) + ": " +
               (pname ? pname : "plugin") + (iname ? " instance \"" + std::string(iname) + "\"" : "") +
               " attribute '" + (key ? key : "") + "' = \"\": an empty value would silently be the "
               "default; give a value or leave the key out");
  }
}

// vessel.motion = six_dof on a scene whose vessel heaves on a slide joint: the joint the
// ahc.vessel drives becomes a free joint of the same name (the five other motions need it).
void FreeVesselJoint(XMLElement* root, const std::string& path) {
  std::vector<std::string> joints;
  std::vector<XMLElement*> all;
  for (std::vector<XMLElement*> todo{root}; !todo.empty();) {
    XMLElement* e = todo.back();
    todo.pop_back();
    all.push_back(e);
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) todo.push_back(c);
  }
  for (XMLElement* e : all) {
    const char* plugin = e->Attribute("plugin");
    if (std::string(e->Name()) != "plugin" || !plugin || std::string(plugin) != "ahc.vessel") {
      continue;
    }
    for (XMLElement* inst = e->FirstChildElement("instance"); inst;
         inst = inst->NextSiblingElement("instance")) {
      std::string joint = "vessel_heave";  // the declared default (plugin/attributes.h)
      for (XMLElement* c = inst->FirstChildElement("config"); c;
           c = c->NextSiblingElement("config")) {
        if (c->Attribute("key") && std::string(c->Attribute("key")) == "joint" &&
            c->Attribute("value")) {
          joint = c->Attribute("value");
        }
      }
      joints.push_back(joint);
    }
  }
  for (XMLElement* e : all) {
    const char* name = e->Attribute("name");
    if (std::string(e->Name()) != "joint" || !name ||
        std::find(joints.begin(), joints.end(), name) == joints.end()) {
      continue;
    }
    const char* type = e->Attribute("type");
    if (type && std::string(type) == "free") continue;
    if (!type || std::string(type) != "slide") {
      FailConfig("vessel.motion = six_dof: model \"" + path + "\" joint \"" + name +
                 "\" (the ahc.vessel's) is neither a slide nor a free joint");
    }
    const std::string kept = name;
    while (const tinyxml2::XMLAttribute* a = e->FirstAttribute()) e->DeleteAttribute(a->Name());
    e->SetName("freejoint");
    e->SetAttribute("name", kept.c_str());
  }
}

// payload.mass: the body the rope ends at (the ahc.rope's hook site, or the end of the first
// ahc.cable instance's tendon) gets this mass,
// its inertia scaled with it. Everything that follows from it (the rope's unstretched length,
// the cylinder's holding pressure, the controller's nominal mass) the plugins derive at load.
void SetPayloadMass(XMLElement* root, const std::string& value, const std::string& path) {
  double mass = 0;
  if (!ParseReal(value, &mass) || !(mass > 0) || mass > 1e6) {
    FailConfig("payload.mass = \"" + value + "\": out of range; allowed: (0, 1e6] kg");
  }
  std::vector<XMLElement*> all;
  std::vector<XMLElement*> stack{root};
  while (!stack.empty()) {
    XMLElement* e = stack.back();
    stack.pop_back();
    all.push_back(e);
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
  }
  // The first config value `key` of an instance of `plugin` ("" if none; `fallback` when the
  // instance leaves it out).
  auto config = [&](const char* plugin, const char* key, const char* fallback) {
    for (XMLElement* e : all) {
      const char* name = e->Attribute("plugin");
      if (std::string(e->Name()) != "plugin" || !name || std::string(name) != plugin) continue;
      for (XMLElement* inst = e->FirstChildElement("instance"); inst;
           inst = inst->NextSiblingElement("instance")) {
        for (XMLElement* c = inst->FirstChildElement("config"); c;
             c = c->NextSiblingElement("config")) {
          if (c->Attribute("key") && std::string(c->Attribute("key")) == key &&
              c->Attribute("value")) {
            return std::string(c->Attribute("value"));
          }
        }
        return std::string(fallback);
      }
    }
    return std::string();
  };
  // The rope with mass names its hook site; the massless rope ends at it.
  std::string site = config("ahc.rope", "hook", "hook");
  const std::string tendon = site.empty() ? config("ahc.cable", "tendon", "cable") : "";
  for (XMLElement* e : all) {
    if (tendon.empty() || std::string(e->Name()) != "spatial" || !e->Attribute("name") ||
        tendon != e->Attribute("name")) {
      continue;
    }
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) == "site" && c->Attribute("site")) site = c->Attribute("site");
      else site.clear();  // the path must end at a site (the hook)
    }
  }
  if (site.empty()) {
    FailConfig("payload.mass: model \"" + path + "\" has no ahc.rope hook nor an ahc.cable rope "
               "ending at a site (the hook), so there is no payload to weigh");
  }
  for (XMLElement* e : all) {
    if (std::string(e->Name()) != "site" || !e->Attribute("name") || site != e->Attribute("name")) continue;
    XMLElement* body = e->Parent() ? e->Parent()->ToElement() : nullptr;
    XMLElement* inertial = body ? body->FirstChildElement("inertial") : nullptr;
    if (!inertial || !inertial->Attribute("mass")) {
      FailConfig("payload.mass: the body of site \"" + site + "\" has no <inertial mass=...> to set");
    }
    const double old = inertial->DoubleAttribute("mass");
    inertial->SetAttribute("mass", FormatNumber(mass).c_str());
    if (const char* diag = inertial->Attribute("diaginertia"); diag && old > 0) {
      std::stringstream in(diag), out;
      double v;
      for (int i = 0; in >> v; ++i) out << (i ? " " : "") << FormatNumber(v * mass / old);
      inertial->SetAttribute("diaginertia", out.str().c_str());
    }
    return;
  }
  FailConfig("payload.mass: site \"" + site + "\" not found in model \"" + path + "\"");
}

}  // namespace

namespace {

// MuJoCo's compile error for a plugin that refused its config leads with a generic line
// ("Error: engine error: plugin->init failed for plugin id N") and carries the plugin's own
// message twice, once truncated: keep the plugin's message, once and whole.
std::string PluginErrorText(const std::string& msg) {
  std::istringstream in(msg);
  std::vector<std::string> kept;
  bool generic = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find("plugin->init failed for plugin id") != std::string::npos) {
      generic = true;
      continue;
    }
    // MuJoCo's error buffer also holds a truncated copy: drop a line another one begins with.
    bool seen = line.empty();
    for (std::string& k : kept) {
      if (k.rfind(line, 0) == 0) seen = true;
      if (!seen && line.rfind(k, 0) == 0) {
        k = line;
        seen = true;
      }
    }
    if (!seen) kept.push_back(line);
  }
  if (!generic || kept.empty()) return msg;
  std::string out;
  for (const std::string& line : kept) out += (out.empty() ? "" : "\n") + line;
  return out;
}

ModelPtr CompileXml(const std::string& xml, const std::string& path) {
  char error[2048] = "";
  mjSpec* spec = mj_parseXMLString(xml.c_str(), nullptr, error, sizeof(error));
  if (!spec) FailConfig("model \"" + path + "\": " + error);
  mjModel* m = mj_compile(spec, nullptr);
  if (!m) {
    const std::string msg = PluginErrorText(mjs_getError(spec));
    mj_deleteSpec(spec);
    FailConfig("model \"" + path + "\": " + msg);
  }
  mj_deleteSpec(spec);
  return ModelPtr(m);
}

// A site's world position at the reference pose (every joint at 0: body frames composed).
void ReferenceSitePos(const mjModel* m, int site, mjtNum out[3]) {
  mjtNum pos[3], quat[4];
  mju_copy3(pos, m->site_pos + 3 * site);
  mju_copy4(quat, m->site_quat + 4 * site);
  for (int b = m->site_bodyid[site]; b > 0; b = m->body_parentid[b]) {
    mjtNum rotated[3], q[4];
    mju_rotVecQuat(rotated, pos, m->body_quat + 4 * b);
    mju_add3(pos, rotated, m->body_pos + 3 * b);
    mju_mulQuat(q, m->body_quat + 4 * b, quat);
    mju_copy4(quat, q);
  }
  mju_copy3(out, pos);
}

// rope.length: compiles the model as edited so far, finds the ahc.rope's exit point and hook,
// and moves the hook's body so that it hangs at rest on `value` metres of paid-out rope.
void PlaceForRopeLength(tinyxml2::XMLDocument& doc, const std::string& value,
                        const std::string& path) {
  double length = 0;
  if (!ParseReal(value, &length) || !(length >= 1) || length > 20000) {
    FailConfig("rope.length = \"" + value + "\": out of range; allowed: [1, 20000] m");
  }
  // Compiled as it is so far (MuJoCo's compiler makes an mjData, so the plugins initialize at
  // the old placement: there the winches hold, their stop could lie behind them, and the rope's
  // MBL is not checked, the final model checks it at the new one).
  tinyxml2::XMLDocument copy;
  doc.DeepCopy(&copy);
  std::vector<XMLElement*> todo{copy.RootElement()};
  while (!todo.empty()) {
    XMLElement* e = todo.back();
    todo.pop_back();
    const char* plugin = e->Attribute("plugin");
    const bool winch = plugin && std::string(plugin) == "ahc.winch";
    const bool rope = plugin && std::string(plugin) == "ahc.rope";
    if (std::string(e->Name()) == "plugin" && (winch || rope)) {
      for (XMLElement* inst = e->FirstChildElement("instance"); inst;
           inst = inst->NextSiblingElement("instance")) {
        SetConfig(inst, winch ? "speed" : "mbl", winch ? "0" : "1e9");
        if (rope) SetConfig(inst, "max_ratio", "1e9");  // that MBL is no rope's
      }
    }
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) todo.push_back(c);
  }
  tinyxml2::XMLPrinter printer;
  copy.Print(&printer);
  ModelPtr model;
  try {
    model = CompileXml(printer.CStr(), path);
  } catch (const ConfigError& e) {
    FailConfig("rope.length = " + value + ": the model as written, at its own rope length (before "
               "the payload is placed), is refused: " + e.what());
  }
  const mjModel* m = model.get();
  int rope = -1;
  for (int i = 0; i < m->nplugin && rope < 0; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (p && std::string(p->name) == "ahc.rope") rope = i;
  }
  if (rope < 0) FailConfig("rope.length: model \"" + path + "\" has no ahc.rope");
  const WireRopeParams p =
      WireRopeParams::From(plugin::ReadConfig(m, rope, WireRopeParams::Specs(), "ahc.rope"));
  const ParamSet map = plugin::ReadConfig(m, rope, plugin::kRopeMapping, "ahc.rope");
  const int tendon = mj_name2id(m, mjOBJ_TENDON, map.Text("tendon").c_str());
  const int hook = mj_name2id(m, mjOBJ_SITE, map.Text("hook").c_str());
  if (tendon < 0 || hook < 0) FailConfig("rope.length: the ahc.rope's tendon or hook is missing");
  const int last = m->tendon_adr[tendon] + m->tendon_num[tendon] - 1;
  if (m->wrap_type[last] != mjWRAP_SITE) FailConfig("rope.length: the rope's tendon must end at a site");
  const int body = m->site_bodyid[hook];
  if (m->body_parentid[body] != 0) {
    FailConfig("rope.length: the payload body (of site \"" + map.Text("hook") + "\") must be a "
               "child of worldbody, to be placed");
  }
  mjtNum top[3], at[3];
  ReferenceSitePos(m, m->wrap_objid[last], top);
  ReferenceSitePos(m, hook, at);
  const Vec3 g(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  const double mass = m->body_subtreemass[body];
  double drop = WireRope(p, length, mass, g).StaticHangingLength(mass * g.norm());
  // In water (the model's ahc.water): the rope and, where it is the water's payload, the
  // payload weigh less; the same statics as the rope's own (rope.cc), a few passes on the
  // payload's submergence at the new place.
  const SceneWater water = ReadSceneWater(m);
  if (water.present) {
    const RopeWater rope_water = RopeWater::In(water.water.density, g.norm(), p.mass_per_length);
    const Vec3 top_v(top[0], top[1], top[2]), down = g.normalized();
    const double centre_below_hook = at[2] - m->body_pos[3 * body + 2];
    const bool wet_payload = water.payload_body == body;
    for (int pass = 0; pass < 6; ++pass) {
      const double centre = (top_v + drop * down).z() - centre_below_hook;
      const double w = wet_payload ? water.WeightIn(mass, g.norm(), centre) : mass * g.norm();
      const WireRope rope(p, length, mass, g, rope_water);
      drop = rope.Static(top_v, down, w).hanging_length;
    }
  }
  const Vec3 target = Vec3(top[0], top[1], top[2]) + drop * g.normalized();
  const Vec3 shift = target - Vec3(at[0], at[1], at[2]);
  const char* name = mj_id2name(m, mjOBJ_BODY, body);
  std::vector<XMLElement*> stack{doc.RootElement()};
  while (!stack.empty()) {
    XMLElement* e = stack.back();
    stack.pop_back();
    if (std::string(e->Name()) == "body" && e->Attribute("name") && name &&
        std::string(e->Attribute("name")) == name) {
      const Vec3 pos = Vec3(m->body_pos[3 * body], m->body_pos[3 * body + 1],
                            m->body_pos[3 * body + 2]) + shift;
      char buf[128];
      std::snprintf(buf, sizeof(buf), "%.12g %.12g %.12g", pos.x(), pos.y(), pos.z());
      e->SetAttribute("pos", buf);
      return;
    }
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
  }
  FailConfig("rope.length: the payload body has no name in \"" + path + "\"");
}

}  // namespace

double SceneWater::WeightIn(double mass, double g, double centre_z) const {
  if (!present) return mass * g;
  return (mass - water.density * payload.volume * StillSubmerged(payload, centre_z)) * g;
}

double SceneWater::AddedMassAt(double centre_z) const {
  if (!present) return 0.0;
  return StillSubmerged(payload, centre_z) * payload.FullAddedMass(water.density);
}

SceneWater ReadSceneWater(const mjModel* m) {
  SceneWater w;
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* wp = mjp_getPluginAtSlot(m->plugin[i]);
    if (!wp || std::string(wp->name) != "ahc.water") continue;
    w.present = true;
    w.water = WaterParams::From(plugin::ReadConfig(m, i, WaterParams::Specs(), "ahc.water"));
    w.payload = PayloadHydroParams::From(
        plugin::ReadConfig(m, i, PayloadHydroParams::Specs(), "ahc.water"));
    const ParamSet map = plugin::ReadConfig(m, i, plugin::kWaterMapping, "ahc.water");
    w.payload_body = mj_name2id(m, mjOBJ_BODY, map.Text("payload").c_str());
    break;
  }
  return w;
}

std::string PluginLibraryPath() {
  if (const char* env = std::getenv("AHC_PLUGIN_LIB"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return (exe.parent_path().parent_path() / "lib" / "libahc_plugin.so").string();
}

std::string DataDir() {
  if (const char* env = std::getenv("AHC_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const fs::path root = fs::read_symlink("/proc/self/exe", ec).parent_path().parent_path();
  for (const fs::path& dir : {root.parent_path(), root / "share" / "ahc"}) {
    if (fs::is_directory(dir / "models", ec) && fs::is_directory(dir / "scripts", ec)) {
      return dir.string();
    }
  }
  return (root / "share" / "ahc").string();
}

std::string PythonPath() {
  if (const char* env = std::getenv("AHC_PYTHON"); env && *env) return env;
  std::error_code ec;
  const fs::path venv = fs::path(DataDir()) / ".venv" / "bin" / "python";
  return fs::exists(venv, ec) ? venv.string() : "python3";
}

int RunProgram(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int SpawnWithInput(std::vector<std::string> args, int* input) {
  *input = -1;
  int ends[2];
  // Close-on-exec: no other child inherits the parent's end (which would hide end of input).
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, ends) != 0) return -1;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, ends[1], STDIN_FILENO);
  pid_t pid;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(ends[1]);
  if (rc != 0) {
    close(ends[0]);
    return -1;
  }
  shutdown(ends[0], SHUT_RD);
  *input = ends[0];
  return pid;
}

int WaitProgram(int pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// What the plugin library derived at load for instance i (plugin/register.cc's
// ahc_derived_attributes): key -> value.
std::map<std::string, double> DerivedAttributes(const mjModel* m, int i) {
  using Fn = int (*)(const mjModel*, int, char*, int);
  void* lib = dlopen(PluginLibraryPath().c_str(), RTLD_NOW | RTLD_NOLOAD);
  Fn fn = lib ? reinterpret_cast<Fn>(dlsym(lib, "ahc_derived_attributes")) : nullptr;
  if (lib) dlclose(lib);  // LoadModel keeps its own reference
  if (!fn) {
    FailConfig("plugin library \"" + PluginLibraryPath() + "\" has no ahc_derived_attributes");
  }
  std::string text(4096, '\0');
  int n = fn(m, i, text.data(), static_cast<int>(text.size()));
  if (n >= static_cast<int>(text.size())) {
    text.assign(n + 1, '\0');
    n = fn(m, i, text.data(), static_cast<int>(text.size()));
  }
  if (n < 0) FailConfig(text.c_str());
  std::map<std::string, double> out;
  std::istringstream lines(text.substr(0, n));
  for (std::string line; std::getline(lines, line);) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    out[line.substr(0, eq)] = std::strtod(line.c_str() + eq + 1, nullptr);
  }
  return out;
}

void LoadPlugins() {
  static std::once_flag once;
  std::call_once(once, [] {
    const std::string lib = PluginLibraryPath();
    if (!fs::is_regular_file(lib)) {
      FailConfig("plugin library \"" + lib + "\" not found (set AHC_PLUGIN_LIB)");
    }
    mj_loadPluginLibrary(lib.c_str());
  });
  if (!mjp_getPlugin("ahc.vessel", nullptr)) {
    FailConfig("plugin library \"" + PluginLibraryPath() + "\" did not register ahc.vessel");
  }
}

void RequireOutputApartFromInputs(
    const std::string& out_dir, const std::string& flag,
    const std::vector<std::pair<std::string, std::string>>& inputs) {
  std::error_code ec;
  if (!fs::exists(out_dir, ec)) return;  // a new folder holds no input
  for (const auto& [label, path] : inputs) {
    if (path.empty()) continue;
    const fs::path folder = fs::absolute(path).parent_path();
    if (fs::equivalent(folder, out_dir, ec)) {
      FailConfig(flag + " \"" + out_dir + "\": is the folder of the " + label + " \"" + path +
                 "\"; the outputs written there could overwrite it; give another folder");
    }
  }
}

std::vector<std::string> ModelFiles(const std::string& resolved_xml) {
  std::vector<std::string> files;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(resolved_xml.c_str()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) return files;
  fs::path assets;
  if (const XMLElement* c = doc.RootElement()->FirstChildElement("compiler")) {
    if (const char* a = c->Attribute("assetdir")) assets = a;
  }
  for (std::vector<XMLElement*> todo{doc.RootElement()}; !todo.empty();) {
    XMLElement* e = todo.back();
    todo.pop_back();
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) todo.push_back(c);
    const char* key = e->Attribute("key");
    const char* value = e->Attribute("value");
    if (std::string(e->Name()) == "config" && key && IsFileKey(key) && value && *value) {
      files.emplace_back(value);
    } else if (const char* f = e->Attribute("file"); f && std::string(e->Name()) != "include") {
      files.push_back(fs::path(f).is_relative() ? (assets / f).string() : std::string(f));
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string RelativeXml(const std::string& xml, const std::string& dir) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str()) != tinyxml2::XML_SUCCESS || !doc.RootElement()) return xml;
  auto relative = [&](XMLElement* e, const char* attr) {
    const char* v = e->Attribute(attr);
    if (v && fs::path(v).is_absolute()) {
      e->SetAttribute(attr, fs::path(v).lexically_relative(fs::absolute(dir)).string().c_str());
    }
  };
  for (std::vector<XMLElement*> todo{doc.RootElement()}; !todo.empty();) {
    XMLElement* e = todo.back();
    todo.pop_back();
    const std::string name = e->Name();
    if (name == "compiler") {
      for (const char* a : {"assetdir", "meshdir", "texturedir"}) relative(e, a);
    }
    if (name == "include") relative(e, "file");
    if (name == "config" && e->Attribute("key") && IsFileKey(e->Attribute("key"))) {
      relative(e, "value");
    }
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) todo.push_back(c);
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

ModelPtr LoadModel(const std::string& path, const std::vector<PluginOverride>& overrides,
                   std::string* resolved_xml) {
  LoadPlugins();
  RequireInputFile(path, "model \"" + path + "\"", kMaxScenarioBytes);
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    FailConfig("model \"" + path + "\": " + doc.ErrorStr());
  }
  XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "mujoco") {
    FailConfig("model \"" + path + "\": root element is not <mujoco>");
  }
  InlineIncludes(doc, root, fs::absolute(path).parent_path(), path);
  RejectEmptyConfig(root, path);
  for (const PluginOverride& o : overrides) {
    if (o.attributes.empty()) continue;
    if (o.plugin == kRopeLengthOverride) continue;  // below, on the compiled model
    if (o.plugin == kPayloadOverride) {
      for (const auto& [k, v] : o.attributes) {
        if (k == "mass") SetPayloadMass(root, v, path);
      }
      continue;
    }
    int found = 0;
    for (XMLElement* ext = root->FirstChildElement("extension"); ext;
         ext = ext->NextSiblingElement("extension")) {
      for (XMLElement* p = ext->FirstChildElement("plugin"); p;
           p = p->NextSiblingElement("plugin")) {
        const char* name = p->Attribute("plugin");
        if (!name || o.plugin != name) continue;
        for (XMLElement* inst = p->FirstChildElement("instance"); inst;
             inst = inst->NextSiblingElement("instance")) {
          for (const auto& [k, v] : o.attributes) SetConfig(inst, k, v);
          ++found;
        }
      }
    }
    if (found == 0) {
      FailConfig("model \"" + path + "\": the scenario sets " + o.plugin + " attributes (" +
                 o.attributes.front().first + ", ...) but the model has no " + o.plugin +
                 " instance");
    }
  }
  for (const PluginOverride& o : overrides) {
    if (o.plugin != "ahc.vessel") continue;
    for (const auto& [k, v] : o.attributes) {
      if (k == "motion" && v == "six_dof") FreeVesselJoint(root, path);
    }
  }
  AbsolutizePaths(root, fs::absolute(path).parent_path());
  for (const PluginOverride& o : overrides) {
    if (o.plugin != kRopeLengthOverride) continue;
    for (const auto& [k, v] : o.attributes) {
      if (k == "length") PlaceForRopeLength(doc, v, path);
    }
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  const std::string xml = printer.CStr();
  if (resolved_xml) *resolved_xml = xml;
  return CompileXml(xml, path);
}

}  // namespace ahc::app
