<mujoco model="modal_arrays_6dof">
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
        <body name="left_residual" pos="-0 0 0">
          <inertial pos="0 0 0" mass="2" diaginertia="1 1 1"/>
        </body>
        <body name="left_mode1" pos="-0 0 0">
          <joint name="left_mode1_z" class="/" type="slide" axis="0 0 1" stiffness="99.4856123629807" damping="0.263893782901543"/>
          <inertial pos="0 0 0" mass="7" diaginertia="1e-09 1e-09 1e-09"/>
        </body>
        <body name="left_mode2" pos="-0 0 0">
          <joint name="left_mode2_ry" class="/" type="hinge" axis="0 1 0" stiffness="505.323745335775" damping="1.00530964914873"/>
          <inertial pos="0 0 0" mass="1e-09" diaginertia="10 20 10"/>
        </body>
        <body name="left_mode3" pos="-0 0 0">
          <joint name="left_mode3_y" class="/" type="slide" axis="0 1 0" stiffness="334.382197108908" damping="0.483805268652828"/>
          <inertial pos="0 0 0" mass="7" diaginertia="1e-09 1e-09 1e-09"/>
        </body>
        <body name="left_mode4" pos="-0 0 0">
          <joint name="left_mode4_rx" class="/" type="hinge" axis="1 0 0" stiffness="177.652879219608" damping="0.376991118430775"/>
          <inertial pos="0 0 0" mass="1e-09" diaginertia="2 1 1"/>
        </body>
        <body name="left_mode5" pos="-0 0 0">
          <joint name="left_mode5_x" class="/" type="slide" axis="1 0 0" stiffness="11369.7842700549" damping="6.0318578948924"/>
          <inertial pos="0 0 0" mass="8" diaginertia="1e-09 1e-09 1e-09"/>
        </body>
      </body>
      <body name="right_mount" pos="0.3 0 0">
        <site name="right_mount_site" class="/" pos="0 0 0"/>
        <body name="right_residual" pos="0 0 0">
          <inertial pos="0 0 0" mass="2" diaginertia="1 1 1"/>
        </body>
        <body name="right_mode1" pos="0 0 0">
          <joint name="right_mode1_z" class="/" type="slide" axis="0 0 1" stiffness="99.4856123629807" damping="0.263893782901543"/>
          <inertial pos="0 0 0" mass="7" diaginertia="1e-09 1e-09 1e-09"/>
        </body>
        <body name="right_mode2" pos="0 0 0">
          <joint name="right_mode2_ry" class="/" type="hinge" axis="0 1 0" stiffness="505.323745335775" damping="1.00530964914873"/>
          <inertial pos="0 0 0" mass="1e-09" diaginertia="10 20 10"/>
        </body>
        <body name="right_mode3" pos="0 0 0">
          <joint name="right_mode3_y" class="/" type="slide" axis="0 1 0" stiffness="334.382197108908" damping="0.483805268652828"/>
          <inertial pos="0 0 0" mass="7" diaginertia="1e-09 1e-09 1e-09"/>
        </body>
        <body name="right_mode4" pos="0 0 0">
          <joint name="right_mode4_rx" class="/" type="hinge" axis="1 0 0" stiffness="177.652879219608" damping="0.376991118430775"/>
          <inertial pos="0 0 0" mass="1e-09" diaginertia="2 1 1"/>
        </body>
        <body name="right_mode5" pos="0 0 0">
          <joint name="right_mode5_x" class="/" type="slide" axis="1 0 0" stiffness="11369.7842700549" damping="6.0318578948924"/>
          <inertial pos="0 0 0" mass="8" diaginertia="1e-09 1e-09 1e-09"/>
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
