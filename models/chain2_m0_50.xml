<mujoco model="chain2_m0_50">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 0" integrator="RK4">
    <flag contact="disable" energy="enable"/>
  </option>
  <visual>
    <headlight ambient="0.4 0.4 0.4"/>
  </visual>
  <default>
    <default class="/"/>
  </default>
  <worldbody>
    <body name="actuator" pos="0 0 0" mocap="false">
      <joint name="actuator_x" class="/" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="50" diaginertia="1e-09 1e-09 1e-09"/>
      <geom name="actuator_geom" class="/" type="box" contype="0" conaffinity="0" size="0.04 0.04 0.04" rgba="0.35 0.38 0.45 1"/>
      <site name="actuator_site" class="/" pos="0 0 0"/>
    </body>
    <body name="chain_m1" pos="100 0 0">
      <joint name="chain_m1_x" class="/" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1e-09 1e-09 1e-09"/>
      <geom name="chain_m1_geom" class="/" type="sphere" contype="0" conaffinity="0" size="0.04" rgba="0.95 0.65 0.15 1"/>
      <site name="chain_m1_site" class="/" pos="0 0 0"/>
    </body>
    <body name="chain_m2" pos="200 0 0">
      <joint name="chain_m2_x" class="/" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1e-09 1e-09 1e-09"/>
      <geom name="chain_m2_geom" class="/" type="sphere" contype="0" conaffinity="0" size="0.04" rgba="0.95 0.65 0.15 1"/>
      <site name="chain_m2_site" class="/" pos="0 0 0"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="chain_k1" class="/" springlength="100" width="0.004" stiffness="10" damping="0" rgba="0.25 0.55 0.95 1">
      <site site="actuator_site"/>
      <site site="chain_m1_site"/>
    </spatial>
    <spatial name="chain_k2" class="/" springlength="100" width="0.004" stiffness="10" damping="0" rgba="0.25 0.55 0.95 1">
      <site site="chain_m1_site"/>
      <site site="chain_m2_site"/>
    </spatial>
  </tendon>
  <actuator>
    <motor name="actuator_force" class="/" gear="1" joint="actuator_x"/>
  </actuator>
  <sensor>
    <framepos name="actuator_pos" objtype="site" objname="actuator_site"/>
    <actuatorfrc name="applied_actuator_force" actuator="actuator_force"/>
    <subtreecom name="system_com" body="world"/>
    <tendonpos name="chain_k1_length" tendon="chain_k1"/>
    <tendonvel name="chain_k1_rate" tendon="chain_k1"/>
  </sensor>
</mujoco>
