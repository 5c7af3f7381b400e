<!-- Test rig: the AHC cylinder alone, carrying a rigid 8400 kg load (the scene's static load of
     82.4 kN) on its rod. Used by the hydraulics tests of tests/plugin_test.cc. -->
<mujoco model="cylinder_rig">
  <option timestep="0.001" integrator="implicitfast">
    <flag contact="disable"/>
  </option>
  <extension>
    <plugin plugin="ahc.cylinder">
      <instance name="cylinder">
        <config key="initial_cap_pressure" value="13.4632e6"/>
        <config key="initial_rod_pressure" value="1e6"/>
      </instance>
    </plugin>
    <plugin plugin="ahc.cylinder_sensor"/>
  </extension>
  <worldbody>
    <body name="load">
      <joint name="rod" type="slide" axis="0 0 1" range="-0.15 0.15" solreflimit="0.004 1"/>
      <geom type="box" size="0.5 0.5 0.5" mass="8400" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <plugin name="cylinder" joint="rod" plugin="ahc.cylinder" instance="cylinder"
            ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
  <sensor>
    <jointpos name="piston_pos" joint="rod"/>
    <jointvel name="piston_vel" joint="rod"/>
    <!-- every cylinder and controller quantity, one column each: p_cap, p_rod, valve_cmd, spool,
         cylinder_force, friction_force, ctrl_mode, friction_est, position_ref, velocity_ref,
         heave_input, heave_measured, heave_pred (plugin/hydraulics/cylinder_sensor.h) -->
    <plugin name="cylinder_signals" plugin="ahc.cylinder_sensor">
      <config key="actuator" value="cylinder"/>
    </plugin>
  </sensor>
</mujoco>
