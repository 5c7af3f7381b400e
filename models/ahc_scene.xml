<!--
  Active heave compensator on an 80 m supply vessel (rig scale of Yu et al., IEEE Access 2019).

  World frame: z up, z = 0 at mean sea level; x forward, y to port (outboard, where the load hangs).
  The vessel heaves on the slide joint vessel_heave, driven by the ahc.vessel plugin.
  Rope path (one spatial tendon, ahc.cable): storage winch -> up to the movable pulley on the AHC
  rod -> over it -> down to the deck deflector -> under it -> up to the A-frame sheave -> over it ->
  down to the 4 t payload. Both pulley runs are vertical, so moving the rod by x changes the rope
  on the payload side by 2x.
  The rod is moved by the ahc.cylinder actuator (servo valve + cylinder + LuGre friction); its
  valve command comes from the ahc.controller block (state-constrained VS law); with
  controller kind="off" ctrl is the open-loop valve command (0: centred, uncompensated).
  The cable's drawn width is 0.1 m (4x the 25 mm rope) so it reads in frames; physics uses EA only.
-->
<mujoco model="ahc_scene">
  <compiler angle="degree" autolimits="true"/>
  <!-- 1 ms: the rope-pulley mode (4 EA/L0 on the 400 kg rod, ~115 rad/s) and, later, the
       hydraulics need it. -->
  <option timestep="0.001" integrator="implicitfast" gravity="0 0 -9.81">
    <!-- Contacts: only the <pair>s below (every geom's contype and conaffinity is 0) -->
  </option>
  <size memory="8M"/>
  <statistic center="0 6 10" extent="22"/>

  <extension>
    <plugin plugin="ahc.vessel">
      <instance name="vessel">
        <config key="kind" value="regular"/>
        <config key="amplitude" value="0.2"/>
        <config key="period" value="8"/>
        <config key="ramp" value="10"/>
        <config key="joint" value="vessel_heave"/>
        <!-- motion heave: the vessel only heaves (its slide joint). vessel.motion = six_dof in a
             scenario makes the joint free and drives all six motions from this RAO table. -->
        <config key="rao_file" value="rao/supply_vessel.csv"/>
      </instance>
    </plugin>
    <plugin plugin="ahc.cable">
      <instance name="cable">
        <config key="tendon" value="cable"/>
        <config key="ea" value="4e7"/>
        <!-- unstretched_length is derived: the payload hangs in equilibrium at the reference pose -->
        <config key="damping" value="6000"/>
      </instance>
    </plugin>
    <plugin plugin="ahc.cylinder">
      <!-- The plant. Sizing (docs/hydraulics.md, "Hydraulic sizing"): 90/63 mm cylinder, 21 MPa supply,
           40 L/min @ 70 bar servo valve; holds the payload at p_cap = 13.46 MPa (0.64 p_s). -->
      <instance name="cylinder">
        <config key="bore_diameter" value="0.09"/>
        <config key="rod_diameter" value="0.063"/>
        <config key="supply_pressure" value="21e6"/>
        <config key="tank_pressure" value="0.3e6"/>
        <config key="bulk_modulus" value="1.2e9"/>
        <config key="valve_rated_flow" value="6.6667e-4"/>
        <!-- port reliefs at 25 MPa (19 % over supply): lowering an overrunning load through the
             4-way valve raises the cap pressure to p_t + (A_cap/A_rod)^2 (p_s - p_rod); at 21.5 MPa
             the reliefs would open lowering anything above 4.2 t (docs/hydraulics.md, "Hydraulic sizing") -->
        <config key="relief_pressure" value="25e6"/>
        <!-- initial_cap_pressure is derived: A_cap p_cap - A_rod p_rod = 2 T + m_rod g (82.40 kN) -->
        <config key="initial_rod_pressure" value="1e6"/>
        <config key="controller" value="controller"/>
      </instance>
    </plugin>
    <plugin plugin="ahc.controller">
      <!-- The controller's own block: its nominal model of the plant (which may differ from the
           plant above), gains and the paper's bounds. Measured signals only. -->
      <instance name="controller">
        <config key="kind" value="vs"/>
        <config key="control_period" value="0.001"/>
        <!-- nominal_mass (m_rod + 4 m_payload) and nominal_rod_mass are derived from the model -->
        <config key="position_min" value="-0.12"/>
        <config key="position_max" value="0.12"/>
        <config key="velocity_min" value="-0.09"/>
        <config key="velocity_max" value="0.09"/>
        <config key="acceleration_max" value="0.1"/>
        <config key="heave_joint" value="vessel_heave"/>
        <config key="crane_tip_site" value="rope_exit"/>
        <config key="tension_sensor" value="cable_tension"/>
        <config key="tension_filter_time" value="0"/>
        <config key="k1" value="4"/>
      </instance>
    </plugin>
    <plugin plugin="ahc.cylinder_sensor"/>
    <plugin plugin="ahc.heave"/>
  </extension>

  <visual>
    <global offwidth="1920" offheight="1080" fovy="45" azimuth="-34" elevation="-10"/>
    <quality shadowsize="2048" offsamples="2"/>
    <headlight ambient="0.35 0.35 0.38" diffuse="0.45 0.45 0.45" specular="0.1 0.1 0.1"/>
    <map znear="0.02" zfar="60" haze="0.25"/>
    <rgba haze="0.62 0.72 0.82 1"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.62 0.74 0.88" rgb2="0.16 0.28 0.46"
             width="512" height="3072"/>
    <texture name="sea" type="2d" builtin="flat" rgb1="0.07 0.23 0.34" mark="random" random="0.03" markrgb="0.35 0.5 0.6"
             width="512" height="512"/>
    <texture name="deck" type="2d" builtin="checker" rgb1="0.42 0.40 0.36" rgb2="0.38 0.36 0.33"
             width="256" height="256"/>
    <material name="sea" texture="sea" texrepeat="200 200" reflectance="0" specular="0.4"
              shininess="0.6"/>
    <material name="hull" rgba="0.55 0.10 0.08 1" specular="0.3"/>
    <material name="topside" rgba="0.12 0.18 0.32 1" specular="0.3"/>
    <material name="deck" texture="deck" texrepeat="20 5"/>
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
    <site group="4" size="0.05"/>
    <default class="sheave">
      <geom type="cylinder" material="steel"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" directional="true" pos="-30 40 60" dir="0.4 -0.5 -1" castshadow="true"
           diffuse="0.75 0.72 0.66" specular="0.2 0.2 0.2"/>
    <geom name="sea" type="plane" size="400 400 1" material="sea"/>
    <camera name="overview" pos="-27 24 12.5" xyaxes="-0.5652 -0.8249 0.0000 0.0252 -0.0173 0.9995"/>
    <camera name="payload" pos="-8 24 8" xyaxes="-0.8186 -0.5744 0 0.0817 -0.1164 0.9898"/>

    <!-- from astern, world-fixed, looking forward: the swing across the ship and the roll -->
    <camera name="astern" pos="-32 8 11" xyaxes="0 -1 0 0 0 1"/>

    <body name="vessel">
      <joint name="vessel_heave" type="slide" axis="0 0 1"/>
      <!-- ~6000 t displacement of an 80 m x 18 m supply vessel -->
      <inertial pos="0 0 -1" mass="6e6" diaginertia="2.0e8 3.3e9 3.4e9"/>
      <camera name="closeup" pos="-9 6 8" xyaxes="-0.3624 -0.9320 0 0.2336 -0.0908 0.9681"/>

      <!-- hull: 80 m long, 18 m beam, 5 m draught, deck at z = 3 -->
      <geom name="hull" type="box" pos="0 0 -1" size="40 9 4" material="hull"/>
      <geom name="topside" type="box" pos="0 0 2" size="40.02 9.02 1" material="topside"/>
      <geom name="bow" type="cylinder" pos="40 0 -1" size="9 4" material="hull"/>
      <geom name="bow_top" type="cylinder" pos="40 0 2" size="9.02 1.0" material="topside"/>
      <geom name="deck" type="box" pos="2 0 3.0" size="38 8.8 0.03" material="deck"/>
      <geom name="bulwark_port" type="box" pos="0 8.95 3.6" size="40 0.05 0.6" material="topside"/>
      <geom name="bulwark_stbd" type="box" pos="0 -8.95 3.6" size="40 0.05 0.6" material="topside"/>
      <geom name="superstructure" type="box" pos="30 0 6.5" size="7 8 3.5" material="white"/>
      <geom name="bridge" type="box" pos="32 0 11.5" size="4.5 7 1.5" material="white"/>
      <geom name="bridge_windows" type="box" pos="36.52 0 11.8" size="0.02 6.5 0.6" material="window"/>
      <geom name="mast" type="cylinder" pos="31 0 15" size="0.25 2" material="white"/>
      <geom name="funnel" type="box" pos="24 0 11" size="1.5 2 1.8" material="topside"/>

      <!-- A-frame on the port side: legs at x = +-2.5 leaning outboard, sheave between them -->
      <geom name="aframe_leg_fwd" type="capsule" fromto="2.5 6.5 3 2.5 12 19.6" size="0.35"
            material="frame"/>
      <geom name="aframe_leg_aft" type="capsule" fromto="-2.5 6.5 3 -2.5 12 19.6" size="0.35"
            material="frame"/>
      <geom name="aframe_beam" type="capsule" fromto="-2.6 12 19.6 2.6 12 19.6" size="0.4"
            material="frame"/>
      <geom name="sheave_plate_fwd" type="box" pos="0.22 12 18.9" size="0.04 0.4 0.8"
            material="frame"/>
      <geom name="sheave_plate_aft" type="box" pos="-0.22 12 18.9" size="0.04 0.4 0.8"
            material="frame"/>
      <geom name="sheave" class="sheave" pos="0 12 18.2" zaxis="1 0 0" size="0.6 0.1"/>
      <site name="crane_tip" pos="0 12 18.2"/>
      <!-- where the rope leaves the sheave for the payload: the point whose heave a six-DOF
           vessel's controller compensates (roll turns the sheave under the rope) -->
      <site name="rope_exit" pos="0 12.6 18.2"/>
      <site name="sheave_side" pos="0 12 19.2"/>
      <!-- the rope path's end on the sheave, 1 um outside its rim where the vertical run leaves
           it: both ends of the sheave's wrap are fixed to the vessel, so the wrap keeps its side
           whatever the payload does, and the swinging run pivots here. (Wrapped straight to the
           hook, the wrap's side flips when the hook passes under the sheave's centre; MuJoCo then
           drops the wrap and the rope goes 15 m slack.) -->
      <site name="sheave_exit" pos="0 12.600001 18.2" size="0.02"/>

      <!-- storage winch: the rope leaves the drum vertically at y = 1.6 -->
      <geom name="winch_drum" class="sheave" pos="0 1.1 3.6" zaxis="1 0 0" size="0.5 0.6"
            material="hydraulic"/>
      <geom name="winch_flange_fwd" type="cylinder" pos="0.62 1.1 3.6" zaxis="1 0 0"
            size="0.7 0.03" material="frame"/>
      <geom name="winch_flange_aft" type="cylinder" pos="-0.62 1.1 3.6" zaxis="1 0 0"
            size="0.7 0.03" material="frame"/>
      <geom name="winch_base" type="box" pos="0 1.1 3.15" size="0.8 0.7 0.12" material="frame"/>
      <site name="winch_anchor" pos="0 1.6 3.6"/>

      <!-- AHC cylinder barrel, fixed to the deck; rod axis at y = 2 -->
      <geom name="barrel" type="cylinder" fromto="0 2 3.0 0 2 5.4" size="0.2" material="hydraulic"/>
      <geom name="barrel_cap" type="cylinder" fromto="0 2 5.35 0 2 5.5" size="0.23"
            material="steel"/>
      <geom name="barrel_foot" type="box" pos="0 2 3.1" size="0.35 0.35 0.08" material="frame"/>

      <!-- stroke gauge beside the rod: orange marks at the controller's +-0.12 m bounds, red at
           the +-0.15 m end stops; the pointer on the yoke reads the rod position -->
      <geom name="gauge" type="box" pos="0.32 2.2 6.85" size="0.012 0.012 0.17" material="white"/>
      <geom name="gauge_bound_hi" type="box" pos="0.32 2.2 6.97" size="0.03 0.03 0.005" material="frame"/>
      <geom name="gauge_bound_lo" type="box" pos="0.32 2.2 6.73" size="0.03 0.03 0.005" material="frame"/>
      <geom name="gauge_stop_hi" type="box" pos="0.32 2.2 7.0" size="0.035 0.035 0.005" rgba="0.8 0.1 0.1 1"/>
      <geom name="gauge_stop_lo" type="box" pos="0.32 2.2 6.7" size="0.035 0.035 0.005" rgba="0.8 0.1 0.1 1"/>
      <camera name="stroke" pos="0.9 1.6 6.88" xyaxes="0.719 0.695 0 0 0 1" fovy="40"/>

      <!-- deck deflector sheave: takes the rope from the pulley's right run up to the A-frame -->
      <geom name="deflector" class="sheave" pos="0 2.8 4.2" zaxis="1 0 0" size="0.4 0.1"/>
      <geom name="deflector_plate_fwd" type="box" pos="0.2 2.8 3.6" size="0.04 0.3 0.6"
            material="frame"/>
      <geom name="deflector_plate_aft" type="box" pos="-0.2 2.8 3.6" size="0.04 0.3 0.6"
            material="frame"/>
      <site name="deflector_side" pos="0 2.8 3.4"/>
      <site name="lead_a" pos="0 2.4 5.6"/>
      <site name="lead_b" pos="0 7.31 11.25"/>

      <!-- rod + yoke + movable pulley. The slide range is the mechanical stroke: the end stops. -->
      <body name="rod" pos="0 2 7.2">
        <joint name="rod" type="slide" axis="0 0 1" range="-0.15 0.15" solreflimit="0.004 1"/>
        <inertial pos="0 0 -0.5" mass="400" diaginertia="60 60 5"/>
        <geom name="rod" type="cylinder" fromto="0 0 -2.3 0 0 -0.35" size="0.07" material="chrome"/>
        <geom name="yoke" type="box" pos="0 0 -0.35" size="0.2 0.12 0.06" material="steel"/>
        <geom name="gauge_pointer" type="box" pos="0.26 0.2 -0.35" size="0.06 0.012 0.004"
              rgba="0.05 0.05 0.05 1"/>
        <geom name="yoke_fwd" type="box" pos="0.16 0 -0.1" size="0.03 0.1 0.3" material="steel"/>
        <geom name="yoke_aft" type="box" pos="-0.16 0 -0.1" size="0.03 0.1 0.3" material="steel"/>
        <geom name="pulley" class="sheave" zaxis="1 0 0" size="0.4 0.1"/>
        <site name="pulley_side" pos="0 0 1"/>
      </body>
    </body>

    <!-- 4 t payload (2 x 2 x 1.2 m box), hung from a hook 0.8 m above its top -->
    <body name="payload" pos="0 12.6 5.0">
      <freejoint name="payload"/>
      <inertial pos="0 0 0" mass="4000" diaginertia="1813 1813 2667"/>
      <geom name="payload" type="box" size="1 1 0.6" material="payload"/>
      <geom name="hook" type="capsule" fromto="0 0 1.25 0 0 1.45" size="0.08" material="steel"/>
      <geom name="sling_1" type="capsule" fromto="0 0 1.25 0.9 0.9 0.6" size="0.02" material="rope"/>
      <geom name="sling_2" type="capsule" fromto="0 0 1.25 -0.9 0.9 0.6" size="0.02" material="rope"/>
      <geom name="sling_3" type="capsule" fromto="0 0 1.25 0.9 -0.9 0.6" size="0.02" material="rope"/>
      <geom name="sling_4" type="capsule" fromto="0 0 1.25 -0.9 -0.9 0.6" size="0.02"
            material="rope"/>
      <site name="hook" pos="0 0 1.45"/>
      <site name="payload_cog" pos="0 0 0"/>
    </body>
  </worldbody>

  <tendon>
    <spatial name="cable" width="0.05" material="rope" stiffness="0" damping="0">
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
    <pair geom1="payload" geom2="topside"/>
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
    <!-- closed loop (the cylinder names a controller): ctrl is the compensation switch,
         ctrl <= -0.5 off (valve centred), else on. With kind="off": ctrl is the valve command. -->
    <plugin name="cylinder" joint="rod" plugin="ahc.cylinder" instance="cylinder"
            ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>

  <sensor>
    <plugin name="crane_tip_z" plugin="ahc.heave" objtype="site" objname="crane_tip"/>
    <plugin name="payload_z" plugin="ahc.heave" objtype="site" objname="payload_cog"/>
    <!-- horizontal motion (world axes, from the reference pose) and the vessel's attitude: the
         payload's swing is its offset from below the sheave, payload_x/y - crane_tip_x/y -->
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
    <!-- every cylinder and controller quantity, one column each: p_cap, p_rod, valve_cmd, spool,
         cylinder_force, friction_force, ctrl_mode, friction_est, position_ref, velocity_ref,
         heave_input, heave_measured, heave_pred (plugin/hydraulics/cylinder_sensor.h) -->
    <plugin name="cylinder_signals" plugin="ahc.cylinder_sensor">
      <config key="actuator" value="cylinder"/>
    </plugin>
  </sensor>
</mujoco>
