#include "src/app/model.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>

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
