#include "plugin/vessel/vessel.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "plugin/attributes.h"
#include "plugin/cable/cable.h"
#include "plugin/config.h"
#include "plugin/lifecycle.h"

namespace ahc::plugin {
namespace {

constexpr char kName[] = "ahc.vessel";

}  // namespace

std::unique_ptr<Vessel> Vessel::Create(const mjModel* m, int instance) {
  const ParamSet sea_set = ReadConfig(m, instance, SeaStateParams::Specs(), kName);
  const ParamSet motion_set = ReadConfig(m, instance, VesselMotionParams::Specs(), kName);
  const ParamSet map_set = ReadConfig(m, instance, kVesselMapping, kName);
  const SeaStateParams sea_params = SeaStateParams::From(sea_set);
  const VesselMotionParams motion = VesselMotionParams::From(motion_set);
  SeaState sea(sea_params);
  if (!InReferenceScratch()) sea.CheckMotion(m->opt.timestep);  // once per model, not per scratch
  // z is up and the sea is the Earth's: the heave, the RAOs and the water assume it.
  const mjtNum* gravity = m->opt.gravity;
  const double g = mju_norm3(gravity);
  if (gravity[0] != 0 || gravity[1] != 0 || !(gravity[2] < 0) || g < 9.7 || g > 9.9) {
    FailConfig(std::string(kName) + ": <option gravity> = \"" + FormatNumber(gravity[0]) + " " +
               FormatNumber(gravity[1]) + " " + FormatNumber(gravity[2]) + "\": a vessel at sea "
               "needs the Earth's gravity along -z (z up, 0 at mean sea level); allowed: 0 0 -g "
               "with g in [9.7, 9.9] m/s^2");
  }
  const std::string joint_attr = std::string(kName) + " attribute 'joint'";
  const std::string joint_name = map_set.Text("joint");
  const int joint = RequireId(m, mjOBJ_JOINT, joint_name, joint_attr);
  // One sea drives a vessel: a second instance on the same joint would add its drive force to
  // the first's and its advance would overwrite it.
  for (int i = 0; i < m->nplugin; ++i) {
    const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[i]);
    if (i == instance || !p || std::string(p->name) != kName) continue;
    if (ReadConfig(m, i, kVesselMapping, kName).Text("joint") == joint_name) {
      FailConfig(joint_attr + " = \"" + joint_name + "\": another ahc.vessel instance (\"" +
                 (mj_id2name(m, mjOBJ_PLUGIN, i) ?: "?") + "\") drives the same joint; a joint "
                 "has one vessel motion");
    }
  }
  const int body = m->jnt_bodyid[joint];
  const bool in_world = body > 0 && m->body_parentid[body] == 0;
  const bool six_dof = motion.motion == VesselMotionParams::Motion::kSixDof;
  if (m->jnt_type[joint] == mjJNT_FREE) {
    const mjtNum* q = m->body_quat + 4 * body;
    if (q[0] != 1 || q[1] != 0 || q[2] != 0 || q[3] != 0) {
      FailConfig(joint_attr + " = \"" + joint_name + "\": the free joint's body must not be "
                 "rotated (its frame is the vessel frame: x forward, y to port, z up)");
    }
  } else {
    if (six_dof) {
      FailConfig(std::string(kName) + " attribute motion = six_dof: joint \"" + joint_name +
                 "\" is a " + (m->jnt_type[joint] == mjJNT_SLIDE ? "slide" : "non-free") +
                 " joint, which can only heave; give the vessel body a free joint "
                 "(<freejoint name=\"" + joint_name + "\"/>), or motion = heave");
    }
    const mjtNum* axis = m->jnt_axis + 3 * joint;
    if (m->jnt_type[joint] != mjJNT_SLIDE) {
      FailConfig(joint_attr + " = \"" + joint_name + "\": must be a slide joint or a free joint");
    }
    if (axis[0] != 0 || axis[1] != 0 || axis[2] != 1 || !in_world) {
      FailConfig(joint_attr + " = \"" + joint_name +
                 "\": must be a vertical (axis 0 0 1) slide joint of a body in the world");
    }
  }
  std::optional<VesselMotion> six;
  if (six_dof) {
    const RaoTable table =
        RaoTable::Read(motion.rao_file, std::string(kName) + " attribute rao_file");
    table.CheckPlausible(std::string(kName) + " attribute rao_file = \"" + motion.rao_file + "\"",
                         motion.rao_max_translation, motion.rao_max_rotation);
    six.emplace(sea, table, sea_params.direction);
  }
  return std::unique_ptr<Vessel>(new Vessel(std::move(sea), std::move(six), joint, m));
}

Vessel::Vessel(SeaState sea, std::optional<VesselMotion> motion, int joint, const mjModel* m)
    : sea_(std::move(sea)), motion_(std::move(motion)), free_(m->jnt_type[joint] == mjJNT_FREE),
      body_(m->jnt_bodyid[joint]), qpos_adr_(m->jnt_qposadr[joint]),
      dof_adr_(m->jnt_dofadr[joint]), subtree_mass_(m->body_subtreemass[m->jnt_bodyid[joint]]) {
  for (int i = 0; i < 3; ++i) origin_[i] = m->body_pos[3 * body_ + i];
  if (!free_) return;
  // The subtree at qpos0 in the vessel frame: every body below the vessel's, composed.
  std::vector<std::array<mjtNum, 7>> frame(m->nbody);  // position, quaternion
  frame[body_] = {0, 0, 0, 1, 0, 0, 0};
  std::vector<bool> inside(m->nbody, false);
  inside[body_] = true;
  for (int b = body_; b < m->nbody; ++b) {
    if (b != body_) {
      const int parent = m->body_parentid[b];
      if (!inside[parent]) continue;
      inside[b] = true;
      mjtNum rotated[3];
      mju_rotVecQuat(rotated, m->body_pos + 3 * b, frame[parent].data() + 3);
      for (int i = 0; i < 3; ++i) frame[b][i] = frame[parent][i] + rotated[i];
      mju_mulQuat(frame[b].data() + 3, frame[parent].data() + 3, m->body_quat + 4 * b);
    }
    // Its centre and its principal inertia, rotated into the vessel frame.
    mjtNum r[3], qi[4], rot[9];
    mju_rotVecQuat(r, m->body_ipos + 3 * b, frame[b].data() + 3);
    for (int i = 0; i < 3; ++i) r[i] += frame[b][i];
    mju_mulQuat(qi, frame[b].data() + 3, m->body_iquat + 4 * b);
    mju_quat2Mat(rot, qi);
    double inertia[3][3] = {};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) {
          inertia[i][j] += rot[3 * i + k] * m->body_inertia[3 * b + k] * rot[3 * j + k];
        }
      }
    }
    inertia_.Add(m->body_mass[b], {r[0], r[1], r[2]}, inertia);
  }
  inertia_.Finish();
}

HeaveSample Vessel::HeaveAt(const mjModel* m, double t) const {
  if (!stepper_ || stepper_->dt() != m->opt.timestep) {
    stepper_ = std::make_unique<HeaveStepper>(&sea_, m->opt.timestep);
  }
  return stepper_->At(t);
}

VesselPose Vessel::PoseAt(const mjModel* m, double t) const {
  if (!motion_) {
    const HeaveSample s = HeaveAt(m, t);
    VesselPose p;
    p.q[2] = s.z;
    p.qd[2] = s.zd;
    p.qdd[2] = s.zdd;
    return p;
  }
  if (!motion_stepper_ || motion_stepper_->dt() != m->opt.timestep) {
    motion_stepper_ = std::make_unique<VesselMotionStepper>(&*motion_, m->opt.timestep);
  }
  return motion_stepper_->At(t);
}

void Vessel::Compute(const mjModel* m, mjData* d, int instance, int capability) const {
  double z = 0;
  if (!free_) {
    const HeaveSample s = HeaveAt(m, d->time);
    z = s.z;
    if (capability & mjPLUGIN_PASSIVE) {
      d->qfrc_passive[dof_adr_] += HeaveDriveForce(subtree_mass_, -m->opt.gravity[2], s.zdd);
    }
  } else {
    const VesselPose p = PoseAt(m, d->time);
    z = p.q[2];
    if (capability & mjPLUGIN_PASSIVE) {
      // The rigid subtree's Newton-Euler wrench: force (world) at the origin, moment (body).
      const Wrench f = DriveWrench(inertia_, p, {m->opt.gravity[0], m->opt.gravity[1],
                                                m->opt.gravity[2]});
      for (int i = 0; i < 3; ++i) {
        d->qfrc_passive[dof_adr_ + i] += f.force[i];
        d->qfrc_passive[dof_adr_ + 3 + i] += f.moment[i];
      }
    }
  }
  if (capability & mjPLUGIN_SENSOR) {
    for (int j = 0; j < m->nsensor; ++j) {
      if (m->sensor_type[j] == mjSENS_PLUGIN && m->sensor_plugin[j] == instance) {
        d->sensordata[m->sensor_adr[j]] = z;
      }
    }
  }
}

void Vessel::Advance(const mjModel* m, mjData* d) const {
  if (!free_) {
    const HeaveSample s = HeaveAt(m, d->time);
    d->qpos[qpos_adr_] = s.z;
    d->qvel[dof_adr_] = s.zd;
    return;
  }
  const VesselPose p = PoseAt(m, d->time);
  const std::array<double, 4> q = EulerQuaternion(p.q[3], p.q[4], p.q[5]);
  std::array<double, 3> w, alpha;
  BodyRates(p, &w, &alpha);
  for (int i = 0; i < 3; ++i) {
    d->qpos[qpos_adr_ + i] = origin_[i] + p.q[i];
    d->qvel[dof_adr_ + i] = p.qd[i];
    d->qvel[dof_adr_ + 3 + i] = w[i];
  }
  for (int i = 0; i < 4; ++i) d->qpos[qpos_adr_ + 3 + i] = q[i];
}

VesselSea Vessel::SeaOf(const mjModel* m, int instance) {
  const SeaState sea(
      SeaStateParams::From(ReadConfig(m, instance, SeaStateParams::Specs(), kName)));
  const std::string joint_name = ReadConfig(m, instance, kVesselMapping, kName).Text("joint");
  const int joint =
      RequireId(m, mjOBJ_JOINT, joint_name, std::string(kName) + " attribute 'joint'");
  const int body = m->jnt_bodyid[joint];
  // The heading: the angle of the vessel's x axis (the bow) from the world's, about z.
  const mjtNum* q = m->body_quat + 4 * body;
  const double heading =
      std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
  VesselSea out;
  out.components = sea.SurfaceComponents();
  out.ramp = sea.params().ramp;
  out.heading = heading;
  out.frame = {heading + sea.params().direction, m->body_pos[3 * body], m->body_pos[3 * body + 1]};
  return out;
}

void Vessel::RegisterPlugin() {
  mjpPlugin plugin = NewPlugin<Vessel>(kName, mjPLUGIN_PASSIVE | mjPLUGIN_SENSOR, mjSTAGE_POS);
  plugin.nsensordata = +[](const mjModel*, int, int) { return 1; };
  plugin.advance = +[](const mjModel* m, mjData* d, int instance) {
    InstanceOf<Vessel>(d, instance).Advance(m, d);
  };
  mjp_registerPlugin(&plugin);
}

}  // namespace ahc::plugin
