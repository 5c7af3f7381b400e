// ahc.heave: vertical displacement [m] of a site from where it is in the model's reference pose
// (qpos0). Used for crane_tip_z and payload_z, so heave reads 0 in calm water.
//
// Contract
//   <sensor><plugin name=... plugin="ahc.heave" objtype="site" objname=.../>; no attributes.
//   Output: site_xpos[z] - z_ref, one value, computed at the position stage.
//   z_ref is composed in init from body_pos/body_quat (the body frames at qpos0), which is config
//   only, so copied mjData give identical outputs. No state.
#ifndef AHC_PLUGIN_SENSOR_HEAVE_H_
#define AHC_PLUGIN_SENSOR_HEAVE_H_

#include <memory>
#include <vector>

#include <mujoco/mujoco.h>

namespace ahc::plugin {

class HeaveSensor {
 public:
  static void RegisterPlugin();
  static std::unique_ptr<HeaveSensor> Create(const mjModel* m, int instance);  // throws

  void Compute(const mjModel* m, mjData* d, int instance, int capability) const;

 private:
  struct Output {
    int sensor_adr;
    int site;
    double z_ref;
  };
  explicit HeaveSensor(std::vector<Output> outputs) : outputs_(std::move(outputs)) {}

  std::vector<Output> outputs_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_SENSOR_HEAVE_H_
