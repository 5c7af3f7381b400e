<!--
  Full-scale active heave compensator: a 50 t payload under the side A-frame of a 130 m offshore
  construction vessel, moving in six degrees of freedom. The same plugins as the rig
  (models/ahc_scene.xml); only parameters and geometry differ (docs/full_scale.md).

  World frame: z up, z = 0 at mean sea level. Vessel frame: x forward, y to port, z up, origin at
  the RAO reference point (midships, on the waterline). The vessel body has a free joint that
  ahc.vessel drives with surge, sway, heave, roll, pitch and yaw from the RAO table.
  Rope path (ahc.cable), in the plane x = -20 m, 20 m abaft midships: storage winch -> up to the
  movable pulley on the AHC rod -> over it -> down to the deck deflector -> under it -> up to the
  A-frame sheave (20 m to port, 26 m up) -> over it -> through the exit guide -> down to the 50 t
  payload. Both pulley runs are vertical: moving the rod by x changes the payload's rope by 2x, so
  the +-1.5 m stroke gives +-3 m of payload heave.
  Sizing: the rig scaled by 3.5 in bore (315/220 mm), 10 in stroke (+-1.5 m) and 12.25 in load.
-->
<mujoco model="ahc_fullscale">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast" gravity="0 0 -9.81">
    <!-- Contacts: only the <pair>s below (every geom's contype and conaffinity is 0) -->
  </option>
  <size memory="8M"/>
  <statistic center="-20 12 14" extent="60"/>

  <extension>
    <plugin plugin="ahc.vessel">
      <instance name="vessel">
        <config key="motion" value="six_dof"/>
        <config key="rao_file" value="rao/construction_vessel.csv"/>
        <config key="kind" value="irregular"/>
        <config key="hs" value="2.5"/>
        <config key="tp" value="9"/>
        <!-- waves from 30 deg off the starboard beam, toward 120 deg -->
        <config key="direction" value="120"/>
        <config key="ramp" value="20"/>
        <config key="joint" value="vessel_motion"/>
      </instance>
    </plugin>
    <plugin plugin="ahc.cable">
      <instance name="cable">
        <config key="tendon" value="cable"/>
        <!-- 64 mm wire rope; unstretched_length is derived (the payload hangs in equilibrium) -->
        <config key="ea" value="2.4e8"/>
        <!-- about 5 % of critical for the 1.4 Hz payload-on-rope mode -->
        <config key="damping" value="4.3e4"/>
      </instance>
    </plugin>
    <plugin plugin="ahc.cylinder">
      <!-- 315/220 mm cylinder, 21 MPa supply, 3600 L/min at 70 bar servo valve; holds the payload
           at p_cap = 13.5 MPa (0.64 p_s), as the rig -->
      <instance name="cylinder">
        <config key="bore_diameter" value="0.315"/>
        <config key="rod_diameter" value="0.22"/>
        <config key="dead_volume_cap" value="0.03"/>
        <config key="dead_volume_rod" value="0.03"/>
        <config key="supply_pressure" value="21e6"/>
        <config key="tank_pressure" value="0.3e6"/>
        <config key="bulk_modulus" value="1.2e9"/>
        <config key="valve_rated_flow" value="0.06"/>
        <config key="valve_rated_pressure_drop" value="7e6"/>
        <config key="valve_bandwidth" value="20"/>
        <config key="relief_pressure" value="25e6"/>
        <config key="relief_conductance" value="5e-7"/>
        <config key="initial_rod_pressure" value="1e6"/>
        <config key="friction_sigma0" value="4.9e8"/>
        <config key="friction_sigma1" value="6e5"/>
        <config key="friction_sigma2" value="2.5e4"/>
        <config key="friction_coulomb" value="1.8e4"/>
        <config key="friction_static" value="2.4e4"/>
        <config key="controller" value="controller"/>
      </instance>
    </plugin>
    <plugin plugin="ahc.controller">
      <!-- The controller's own nominal plant (the cylinder above, as designed), its bounds and
           gains. The crane tip's heave comes from the MRU at midships through the lever arm. -->
      <instance name="controller">
        <config key="kind" value="vs"/>
        <config key="control_period" value="0.001"/>
        <config key="nominal_bore_diameter" value="0.315"/>
        <config key="nominal_rod_diameter" value="0.22"/>
        <config key="nominal_dead_volume_cap" value="0.03"/>
        <config key="nominal_dead_volume_rod" value="0.03"/>
        <config key="nominal_supply_pressure" value="21e6"/>
        <config key="nominal_tank_pressure" value="0.3e6"/>
        <config key="nominal_bulk_modulus" value="1.2e9"/>
        <config key="nominal_valve_rated_flow" value="0.06"/>
        <config key="nominal_valve_rated_pressure_drop" value="7e6"/>
        <config key="position_min" value="-1.35"/>
        <config key="position_max" value="1.35"/>
        <config key="velocity_min" value="-0.7"/>
        <config key="velocity_max" value="0.7"/>
        <config key="acceleration_max" value="0.8"/>
        <!-- the plan keeps 5 % off the position and velocity bounds (the rig 2 %): these softer
             loops overshoot the plan's velocity by up to 5 % where it rides the bound -->
        <config key="plan_margin" value="0.05"/>
        <!-- Gains for this plant: the force loop (k2) and the velocity loop (rho over its
             boundary layer, 10 1/s; k1 and phi3's derivative filter softer) stay well below the
             rod's 24 Hz mode on its oil columns, which they would otherwise drive into a limit
             cycle through the 20 Hz valve (the velocity loop starts one between 25 and 50 1/s);
             the tension fed forward is filtered below the 1.4 Hz payload-on-rope mode, which an
             unfiltered force feed-forward makes unstable (the rig's rope mode is 2.5 Hz, its rod
             mode 54 Hz) -->
        <config key="k1" value="3"/>
        <config key="k2" value="10"/>
        <config key="derivative_time" value="0.1"/>
        <config key="rho" value="0.5"/>
        <config key="rho_boundary" value="0.05"/>
        <config key="tension_filter_time" value="0.5"/>
        <config key="observer_eps" value="0.04"/>
        <!-- the nominal valve's lag, 2 zeta / omega of its 20 Hz, zeta 0.7 spool -->
        <config key="fault_spool_lag" value="0.0111"/>
        <config key="heave_joint" value="vessel_motion"/>
        <!-- the point whose heave is compensated: where the rope leaves the sheave -->
        <config key="crane_tip_site" value="sheave_exit"/>
        <config key="tension_sensor" value="cable_tension"/>
        <config key="heave_source" value="mru"/>
        <config key="mru_delay" value="0.5"/>
        <config key="mru_noise" value="0.002"/>
        <!-- the white part of the MRU's roll and pitch error (0.003 deg); 38 m from the crane tip
             it is 1.9 mm of remote-heave noise, beside the 2 mm of the heave itself -->
        <config key="mru_angle_noise" value="5e-5"/>
        <config key="mru_x" value="0"/>
        <config key="mru_y" value="0"/>
        <config key="mru_z" value="0"/>
      </instance>
    </plugin>
    <plugin plugin="ahc.cylinder_sensor"/>
    <plugin plugin="ahc.heave"/>
  </extension>

  <visual>
    <global offwidth="1920" offheight="1080" fovy="45" azimuth="-34" elevation="-10"/>
    <quality shadowsize="2048" offsamples="2"/>
    <headlight ambient="0.35 0.35 0.38" diffuse="0.45 0.45 0.45" specular="0.1 0.1 0.1"/>
    <map znear="0.05" zfar="200" haze="0.25"/>
    <rgba haze="0.62 0.72 0.82 1"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.62 0.74 0.88" rgb2="0.16 0.28 0.46"
             width="512" height="3072"/>
    <texture name="sea" type="2d" builtin="flat" rgb1="0.07 0.23 0.34" mark="random" random="0.03"
             markrgb="0.35 0.5 0.6" width="512" height="512"/>
    <texture name="deck" type="2d" builtin="checker" rgb1="0.42 0.40 0.36" rgb2="0.38 0.36 0.33"
             width="256" height="256"/>
    <material name="sea" texture="sea" texrepeat="300 300" reflectance="0" specular="0.4"
              shininess="0.6"/>
    <material name="hull" rgba="0.15 0.2 0.3 1" specular="0.3"/>
    <material name="topside" rgba="0.9 0.9 0.88 1" specular="0.3"/>
    <material name="deck" texture="deck" texrepeat="30 6"/>
    <material name="white" rgba="0.92 0.92 0.9 1"/>
    <material name="window" rgba="0.1 0.15 0.2 1" specular="0.8" shininess="0.9"/>
    <material name="frame" rgba="0.95 0.55 0.08 1" specular="0.4"/>
    <material name="steel" rgba="0.55 0.57 0.6 1" specular="0.7" shininess="0.7"/>
    <material name="chrome" rgba="0.85 0.86 0.88 1" specular="1" shininess="0.9" reflectance="0.2"/>
    <material name="hydraulic" rgba="0.15 0.38 0.2 1" specular="0.5"/>
    <material name="payload" rgba="0.95 0.78 0.05 1" specular="0.3"/>
    <material name="rope" rgba="0.12 0.12 0.12 1"/>
  </asset>

  <default>
    <geom contype="0" conaffinity="0" group="0"/>
    <site group="4" size="0.1"/>
    <default class="sheave">
      <geom type="cylinder" material="steel"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" directional="true" pos="-60 80 100" dir="0.4 -0.5 -1" castshadow="true"
           diffuse="0.75 0.72 0.66" specular="0.2 0.2 0.2"/>
    <geom name="sea" type="plane" size="1000 1000 1" material="sea"/>
    <camera name="overview" pos="-68 50 26" xyaxes="-0.5615 -0.8275 0 0.1561 -0.1059 0.9820"/>
    <camera name="payload" pos="-46 46 22" xyaxes="-0.6814 -0.7319 0 0.0735 -0.0684 0.9949"/>

    <!-- from astern, world-fixed, looking forward: the swing across the ship and the roll -->
    <camera name="astern" pos="-80 12 21" xyaxes="0 -1 0 0 0 1"/>

    <body name="vessel">
      <freejoint name="vessel_motion"/>
      <!-- ~25000 t displacement of a 130 m x 28 m construction vessel, 7 m draught -->
      <inertial pos="0 0 -1" mass="2.5e7" diaginertia="2.0e9 3.5e10 3.6e10"/>
      <camera name="closeup" pos="-34 -4 14" xyaxes="0.5812 -0.8137 0 0.2271 0.1622 0.9603"/>

      <!-- hull: 130 m long, 28 m beam, 7 m draught, deck at z = 3 -->
      <geom name="hull" type="box" pos="0 0 -2" size="65 14 5" material="hull"/>
      <geom name="bow" type="cylinder" pos="65 0 -2" size="14 5" material="hull"/>
      <geom name="deck" type="box" pos="2 0 3.0" size="63 13.8 0.05" material="deck"/>
      <geom name="bulwark_port" type="box" pos="0 13.95 3.8" size="65 0.05 0.8" material="topside"/>
      <geom name="bulwark_stbd" type="box" pos="0 -13.95 3.8" size="65 0.05 0.8" material="topside"/>
      <geom name="superstructure" type="box" pos="50 0 9" size="10 12 6" material="white"/>
      <geom name="bridge" type="box" pos="53 0 17" size="6 11 2" material="white"/>
      <geom name="bridge_windows" type="box" pos="59.02 0 17.4" size="0.02 10 0.8"
            material="window"/>
      <geom name="mast" type="cylinder" pos="52 0 22" size="0.4 3" material="white"/>

      <!-- A-frame over the port side at x = -20: legs at x = -20 +- 4, sheave between them -->
      <geom name="aframe_leg_fwd" type="capsule" fromto="-16 11 3 -16 20 27.8" size="0.6"
            material="frame"/>
      <geom name="aframe_leg_aft" type="capsule" fromto="-24 11 3 -24 20 27.8" size="0.6"
            material="frame"/>
      <geom name="aframe_beam" type="capsule" fromto="-24.2 20 27.8 -15.8 20 27.8" size="0.7"
            material="frame"/>
      <geom name="sheave_plate_fwd" type="box" pos="-19.6 20 26.9" size="0.06 0.8 1.4"
            material="frame"/>
      <geom name="sheave_plate_aft" type="box" pos="-20.4 20 26.9" size="0.06 0.8 1.4"
            material="frame"/>
      <geom name="sheave" class="sheave" pos="-20 20 26" zaxis="1 0 0" size="1.2 0.25"/>
      <site name="crane_tip" pos="-20 20 26"/>
      <site name="sheave_side" pos="-20 20 27.6"/>
      <!-- the exit guide: the rope leaves the sheave here for the payload, so the payload swings
           about the sheave both along and across it -->
      <site name="sheave_exit" pos="-20 21.21 25.9"/>

      <!-- storage winch: the rope leaves the drum vertically at y = 3 -->
      <geom name="winch_drum" class="sheave" pos="-20 2 4.6" zaxis="1 0 0" size="1.0 1.2"
            material="hydraulic"/>
      <geom name="winch_flange_fwd" type="cylinder" pos="-18.75 2 4.6" zaxis="1 0 0"
            size="1.4 0.05" material="frame"/>
      <geom name="winch_flange_aft" type="cylinder" pos="-21.25 2 4.6" zaxis="1 0 0"
            size="1.4 0.05" material="frame"/>
      <geom name="winch_base" type="box" pos="-20 2 3.25" size="1.5 1.4 0.2" material="frame"/>
      <site name="winch_anchor" pos="-20 3 4.6"/>

      <!-- AHC cylinder barrel, fixed to the deck; rod axis at y = 4 -->
      <geom name="barrel" type="cylinder" fromto="-20 4 3.0 -20 4 9.0" size="0.45"
            material="hydraulic"/>
      <geom name="barrel_cap" type="cylinder" fromto="-20 4 8.9 -20 4 9.2" size="0.5"
            material="steel"/>
      <geom name="barrel_foot" type="box" pos="-20 4 3.2" size="0.8 0.8 0.15" material="frame"/>

      <!-- deck deflector sheave: takes the rope from the pulley's outboard run up to the A-frame -->
      <geom name="deflector" class="sheave" pos="-20 5.8 6.0" zaxis="1 0 0" size="0.8 0.2"/>
      <geom name="deflector_plate_fwd" type="box" pos="-19.65 5.8 4.9" size="0.06 0.6 1.2"
            material="frame"/>
      <geom name="deflector_plate_aft" type="box" pos="-20.35 5.8 4.9" size="0.06 0.6 1.2"
            material="frame"/>
      <site name="deflector_side" pos="-20 5.8 4.6"/>
      <site name="lead_a" pos="-20 5.0 10.5"/>
      <!-- on the tangent from the deflector to the sheave -->
      <site name="lead_b" pos="-20 12.747 16.129"/>

      <!-- rod + yoke + movable pulley. The slide range is the mechanical stroke: the end stops. -->
      <body name="rod" pos="-20 4 13.5">
        <joint name="rod" type="slide" axis="0 0 1" range="-1.5 1.5" solreflimit="0.01 1"/>
        <inertial pos="0 0 -1.5" mass="3000" diaginertia="4000 4000 200"/>
        <geom name="rod" type="cylinder" fromto="0 0 -4.4 0 0 -1.0" size="0.11" material="chrome"/>
        <geom name="yoke" type="box" pos="0 0 -1.0" size="0.5 0.3 0.15" material="steel"/>
        <geom name="yoke_fwd" type="box" pos="0.35 0 -0.4" size="0.06 0.25 0.7" material="steel"/>
        <geom name="yoke_aft" type="box" pos="-0.35 0 -0.4" size="0.06 0.25 0.7" material="steel"/>
        <geom name="pulley" class="sheave" zaxis="1 0 0" size="1.0 0.2"/>
        <site name="pulley_side" pos="0 0 2"/>
      </body>
    </body>

    <!-- 50 t payload (4 x 4 x 2.5 m), hung from a hook 1 m above its top, 4.5 m below the sheave:
         a 5.2 s pendulum, below the wave periods (a rope of 20 m would swing at the 9 s peak) -->
    <body name="payload" pos="-20 21.21 19.15">
      <freejoint name="payload"/>
      <inertial pos="0 0 0" mass="50000" diaginertia="92700 92700 133300"/>
      <geom name="payload" type="box" size="2 2 1.25" material="payload"/>
      <geom name="hook" type="capsule" fromto="0 0 2.0 0 0 2.25" size="0.15" material="steel"/>
      <geom name="sling_1" type="capsule" fromto="0 0 2.0 1.8 1.8 1.25" size="0.04" material="rope"/>
      <geom name="sling_2" type="capsule" fromto="0 0 2.0 -1.8 1.8 1.25" size="0.04" material="rope"/>
      <geom name="sling_3" type="capsule" fromto="0 0 2.0 1.8 -1.8 1.25" size="0.04" material="rope"/>
      <geom name="sling_4" type="capsule" fromto="0 0 2.0 -1.8 -1.8 1.25" size="0.04"
            material="rope"/>
      <site name="hook" pos="0 0 2.25"/>
      <site name="payload_cog" pos="0 0 0"/>
    </body>
  </worldbody>

  <tendon>
    <spatial name="cable" width="0.1" material="rope" stiffness="0" damping="0">
      <site site="winch_anchor"/>
      <geom geom="pulley" sidesite="pulley_side"/>
      <site site="lead_a"/>
      <geom geom="deflector" sidesite="deflector_side"/>
      <site site="lead_b"/>
      <geom geom="sheave" sidesite="sheave_side"/>
      <site site="sheave_exit"/>
      <site site="hook"/>
    </spatial>
  </tendon>

  <!-- The payload against the vessel: a payload that swings into the hull, the deck, the bulwark,
       the A-frame or the deck machinery strikes it, and the impacts are counted (metrics
       payload_impacts, payload_contact_force_max), as a lift analysis needs them. -->
  <contact>
    <pair geom1="payload" geom2="hull"/>
    <pair geom1="payload" geom2="deck"/>
    <pair geom1="payload" geom2="bulwark_port"/>
    <pair geom1="payload" geom2="aframe_leg_fwd"/>
    <pair geom1="payload" geom2="aframe_leg_aft"/>
    <pair geom1="payload" geom2="aframe_beam"/>
    <pair geom1="payload" geom2="winch_drum"/>
    <pair geom1="payload" geom2="barrel"/>
    <pair geom1="payload" geom2="superstructure"/>
  </contact>

  <actuator>
    <!-- ctrl is the compensation switch: ctrl <= -0.5 off (valve centred), else on -->
    <plugin name="cylinder" joint="rod" plugin="ahc.cylinder" instance="cylinder"
            ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>

  <sensor>
    <plugin name="crane_tip_z" plugin="ahc.heave" objtype="site" objname="crane_tip"/>
    <plugin name="payload_z" plugin="ahc.heave" objtype="site" objname="payload_cog"/>
    <plugin name="crane_tip_x" plugin="ahc.heave" objtype="site" objname="crane_tip">
      <config key="quantity" value="x"/>
    </plugin>
    <plugin name="crane_tip_y" plugin="ahc.heave" objtype="site" objname="crane_tip">
      <config key="quantity" value="y"/>
    </plugin>
    <plugin name="payload_x" plugin="ahc.heave" objtype="site" objname="payload_cog">
      <config key="quantity" value="x"/>
    </plugin>
    <plugin name="payload_y" plugin="ahc.heave" objtype="site" objname="payload_cog">
      <config key="quantity" value="y"/>
    </plugin>
    <plugin name="vessel_roll" plugin="ahc.heave" objtype="site" objname="crane_tip">
      <config key="quantity" value="roll"/>
    </plugin>
    <plugin name="vessel_pitch" plugin="ahc.heave" objtype="site" objname="crane_tip">
      <config key="quantity" value="pitch"/>
    </plugin>
    <plugin name="heave_ref" instance="vessel"/>
    <jointpos name="piston_pos" joint="rod"/>
    <jointvel name="piston_vel" joint="rod"/>
    <plugin name="cable_tension" instance="cable"/>
    <!-- the payload's contacts with the vessel: how many, and their net force on it -->
    <contact name="payload_contacts" geom1="payload" subtree2="vessel" data="found"/>
    <contact name="payload_contact_force" geom1="payload" subtree2="vessel" data="force"
             reduce="netforce"/>
    <plugin name="cylinder_signals" plugin="ahc.cylinder_sensor">
      <config key="actuator" value="cylinder"/>
    </plugin>
  </sensor>
</mujoco>
