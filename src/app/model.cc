#include "src/app/model.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <vector>

#include <tinyxml2.h>

#include "src/core/params.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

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
void AbsolutizePaths(XMLElement* root, const fs::path& dir) {
  XMLElement* compiler = root->FirstChildElement("compiler");
  if (!compiler) compiler = root->InsertNewChildElement("compiler");
  for (const char* a : {"assetdir", "meshdir", "texturedir"}) {
    if (compiler->Attribute(a)) Absolutize(compiler, a, dir);
  }
  if (!compiler->Attribute("assetdir") && !compiler->Attribute("meshdir") &&
      !compiler->Attribute("texturedir")) {
    compiler->SetAttribute("assetdir", dir.string().c_str());
  }
  // <include file=...> anywhere in the tree.
  std::vector<XMLElement*> stack{root};
  while (!stack.empty()) {
    XMLElement* e = stack.back();
    stack.pop_back();
    if (std::string(e->Name()) == "include") Absolutize(e, "file", dir);
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
  }
}

// payload.mass: the body the rope (the first ahc.cable instance's tendon) ends at gets this mass,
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
  std::string tendon;
  for (XMLElement* e : all) {
    const char* plugin = e->Attribute("plugin");
    if (std::string(e->Name()) != "plugin" || !plugin || std::string(plugin) != "ahc.cable") continue;
    for (XMLElement* inst = e->FirstChildElement("instance"); inst && tendon.empty();
         inst = inst->NextSiblingElement("instance")) {
      for (XMLElement* c = inst->FirstChildElement("config"); c; c = c->NextSiblingElement("config")) {
        if (c->Attribute("key") && std::string(c->Attribute("key")) == "tendon" && c->Attribute("value")) {
          tendon = c->Attribute("value");
        }
      }
    }
  }
  std::string site;
  for (XMLElement* e : all) {
    if (std::string(e->Name()) != "spatial" || !e->Attribute("name") || tendon != e->Attribute("name")) continue;
    for (XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) == "site" && c->Attribute("site")) site = c->Attribute("site");
      else site.clear();  // the path must end at a site (the hook)
    }
  }
  if (site.empty()) {
    FailConfig("payload.mass: model \"" + path + "\" has no ahc.cable rope ending at a site (the "
               "hook), so there is no payload to weigh");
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

std::string PluginLibraryPath() {
  if (const char* env = std::getenv("AHC_PLUGIN_LIB"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return (exe.parent_path().parent_path() / "lib" / "libahc_plugin.so").string();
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

ModelPtr LoadModel(const std::string& path, const std::vector<PluginOverride>& overrides,
                   std::string* resolved_xml) {
  LoadPlugins();
  if (!fs::is_regular_file(path)) FailConfig("model \"" + path + "\": file not found");
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    FailConfig("model \"" + path + "\": " + doc.ErrorStr());
  }
  XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "mujoco") {
    FailConfig("model \"" + path + "\": root element is not <mujoco>");
  }
  for (const PluginOverride& o : overrides) {
    if (o.attributes.empty()) continue;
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
  AbsolutizePaths(root, fs::absolute(path).parent_path());
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  const std::string xml = printer.CStr();
  if (resolved_xml) *resolved_xml = xml;

  char error[2048] = "";
  mjSpec* spec = mj_parseXMLString(xml.c_str(), nullptr, error, sizeof(error));
  if (!spec) FailConfig("model \"" + path + "\": " + error);
  mjModel* m = mj_compile(spec, nullptr);
  if (!m) {
    const std::string msg = mjs_getError(spec);
    mj_deleteSpec(spec);
    FailConfig("model \"" + path + "\": " + msg);
  }
  mj_deleteSpec(spec);
  return ModelPtr(m);
}

}  // namespace ahc::app
