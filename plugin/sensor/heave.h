// ahc.heave: displacement of a site from where it is in the model's reference pose (qpos0), or
// the roll or pitch of its frame. Used for crane_tip_z and payload_z (heave reads 0 in calm
// water), crane_tip_x/y and payload_x/y (the payload's swing), vessel_roll and vessel_pitch.
//
// Contract
//   <sensor><plugin name=... plugin="ahc.heave" objtype="site" objname=...> with the optional
//     attribute `quantity` (plugin/README.md): x, y, z [m] along the world axes, or roll, pitch
//     [rad] (Z-Y-X Euler angles, src/core/sea/vessel_motion.h) of the site's frame relative to its
//     reference orientation.
//   Output: one value, computed at the position stage: site_xpos[axis] - ref[axis], or the angle
//     of site_xmat ref^T.
//   The reference is composed in init from body_pos/body_quat (the body frames at qpos0), which
//   is config only, so copied mjData give identical outputs. No state.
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
    int quantity;        // 0, 1, 2: x, y, z; 3 roll, 4 pitch
    double ref[3];       // the site's position at qpos0 [m]
    double ref_rot[9];   // its orientation at qpos0
  };
  explicit HeaveSensor(std::vector<Output> outputs) : outputs_(std::move(outputs)) {}

  std::vector<Output> outputs_;
};

}  // namespace ahc::plugin

#endif  // AHC_PLUGIN_SENSOR_HEAVE_H_
