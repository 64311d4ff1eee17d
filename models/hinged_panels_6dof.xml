<mujoco model="hinged_panels_6dof">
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
    <site name="world_frame" class="/" pos="0 0 0"/>
    <body name="bus" pos="0 0 0">
      <freejoint name="bus_free"/>
      <inertial pos="0 0 0" mass="50" fullinertia="0.260416666666667 0.260416666666667 0.260416666666667 0 0 0"/>
      <geom name="bus_geom" class="/" type="box" contype="0" conaffinity="0" size="0.34 0.125 0.04" rgba="0.35 0.38 0.45 1"/>
      <site name="bus_centre" class="/" pos="0 0 0"/>
      <body name="left_mount" pos="-0.3 0 0">
        <site name="left_mount_site" class="/" pos="0 0 0"/>
        <body name="left_panel1" pos="-0 0 0" quat="0 0 0 1">
          <joint name="left_hinge1" class="/" type="hinge" axis="0 1 0" stiffness="4000" damping="1"/>
          <inertial pos="0.75 0 0" mass="6" diaginertia="0.5 1.125 1.625"/>
          <geom name="left_panel1_geom" class="/" type="box" contype="0" conaffinity="0" size="0.75 0.5 0.01" mass="0" pos="0.75 0 0" rgba="0.2 0.3 0.7 1"/>
          <body name="left_panel2" pos="1.5 0 0">
            <joint name="left_hinge2" class="/" type="hinge" axis="0 1 0" stiffness="4000" damping="1"/>
            <inertial pos="0.75 0 0" mass="6" diaginertia="0.5 1.125 1.625"/>
            <geom name="left_panel2_geom" class="/" type="box" contype="0" conaffinity="0" size="0.75 0.5 0.01" mass="0" pos="0.75 0 0" rgba="0.2 0.3 0.7 1"/>
            <body name="left_tip" pos="1.5 0 0"/>
          </body>
        </body>
      </body>
      <body name="right_mount" pos="0.3 0 0">
        <site name="right_mount_site" class="/" pos="0 0 0"/>
        <body name="right_panel1" pos="0 0 0">
          <joint name="right_hinge1" class="/" type="hinge" axis="0 1 0" stiffness="4000" damping="1"/>
          <inertial pos="0.75 0 0" mass="6" diaginertia="0.5 1.125 1.625"/>
          <geom name="right_panel1_geom" class="/" type="box" contype="0" conaffinity="0" size="0.75 0.5 0.01" mass="0" pos="0.75 0 0" rgba="0.2 0.3 0.7 1"/>
          <body name="right_panel2" pos="1.5 0 0">
            <joint name="right_hinge2" class="/" type="hinge" axis="0 1 0" stiffness="4000" damping="1"/>
            <inertial pos="0.75 0 0" mass="6" diaginertia="0.5 1.125 1.625"/>
            <geom name="right_panel2_geom" class="/" type="box" contype="0" conaffinity="0" size="0.75 0.5 0.01" mass="0" pos="0.75 0 0" rgba="0.2 0.3 0.7 1"/>
            <body name="right_tip" pos="1.5 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="force_x" class="/" gear="1 0 0 0 0 0" site="bus_centre" refsite="world_frame"/>
    <motor name="force_y" class="/" gear="0 1 0 0 0 0" site="bus_centre" refsite="world_frame"/>
    <motor name="force_z" class="/" gear="0 0 1 0 0 0" site="bus_centre" refsite="world_frame"/>
    <motor name="torque_x" class="/" gear="0 0 0 1 0 0" site="bus_centre" refsite="world_frame"/>
    <motor name="torque_y" class="/" gear="0 0 0 0 1 0" site="bus_centre" refsite="world_frame"/>
    <motor name="torque_z" class="/" gear="0 0 0 0 0 1" site="bus_centre" refsite="world_frame"/>
  </actuator>
  <sensor>
    <force name="left_mount_force" site="left_mount_site"/>
    <torque name="left_mount_torque" site="left_mount_site"/>
    <force name="right_mount_force" site="right_mount_site"/>
    <torque name="right_mount_torque" site="right_mount_site"/>
    <framepos name="bus_pos" objtype="site" objname="bus_centre"/>
    <framequat name="bus_quat" objtype="site" objname="bus_centre"/>
    <actuatorfrc name="applied_force_x" actuator="force_x"/>
    <actuatorfrc name="applied_force_y" actuator="force_y"/>
    <actuatorfrc name="applied_force_z" actuator="force_z"/>
    <actuatorfrc name="applied_torque_x" actuator="torque_x"/>
    <actuatorfrc name="applied_torque_y" actuator="torque_y"/>
    <actuatorfrc name="applied_torque_z" actuator="torque_z"/>
    <subtreecom name="system_com" body="world"/>
  </sensor>
</mujoco>
