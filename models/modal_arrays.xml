<mujoco model="modal_arrays">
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
    <body name="bus" pos="0 0 0">
      <joint name="bus_x" class="/" type="slide" axis="1 0 0"/>
      <joint name="bus_y" class="/" type="slide" axis="0 1 0"/>
      <joint name="bus_theta" class="/" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="50" diaginertia="0.260416666666667 0.260416666666667 0.260416666666667"/>
      <geom name="bus_geom" class="/" type="box" contype="0" conaffinity="0" size="0.34 0.125 0.04" rgba="0.35 0.38 0.45 1"/>
      <site name="bus_centre" class="/" pos="0 0 0"/>
      <body name="left_mount" pos="-0.3 0 0">
        <site name="left_mount_site" class="/" pos="0 0 0"/>
        <body name="left_residual" pos="-0 0 0">
          <inertial pos="0 0 0" mass="2" diaginertia="1 1 1"/>
        </body>
        <body name="left_mode1" pos="-0 0 0">
          <joint name="left_mode1_rz" class="/" type="hinge" axis="0 0 1" stiffness="505.323745335775" damping="1.00530964914873"/>
          <inertial pos="0 0 0" mass="1e-09" diaginertia="10 10 20"/>
        </body>
        <body name="left_mode2" pos="-0 0 0">
          <joint name="left_mode2_y" class="/" type="slide" axis="0 1 0" stiffness="334.382197108908" damping="0.483805268652828"/>
          <inertial pos="0 0 0" mass="7" diaginertia="1e-09 1e-09 1e-09"/>
        </body>
        <body name="left_mode3" pos="-0 0 0">
          <joint name="left_mode3_x" class="/" type="slide" axis="1 0 0" stiffness="11369.7842700549" damping="6.0318578948924"/>
          <inertial pos="0 0 0" mass="8" diaginertia="1e-09 1e-09 1e-09"/>
        </body>
      </body>
      <body name="right_mount" pos="0.3 0 0">
        <site name="right_mount_site" class="/" pos="0 0 0"/>
        <body name="right_residual" pos="0 0 0">
          <inertial pos="0 0 0" mass="2" diaginertia="1 1 1"/>
        </body>
        <body name="right_mode1" pos="0 0 0">
          <joint name="right_mode1_rz" class="/" type="hinge" axis="0 0 1" stiffness="505.323745335775" damping="1.00530964914873"/>
          <inertial pos="0 0 0" mass="1e-09" diaginertia="10 10 20"/>
        </body>
        <body name="right_mode2" pos="0 0 0">
          <joint name="right_mode2_y" class="/" type="slide" axis="0 1 0" stiffness="334.382197108908" damping="0.483805268652828"/>
          <inertial pos="0 0 0" mass="7" diaginertia="1e-09 1e-09 1e-09"/>
        </body>
        <body name="right_mode3" pos="0 0 0">
          <joint name="right_mode3_x" class="/" type="slide" axis="1 0 0" stiffness="11369.7842700549" damping="6.0318578948924"/>
          <inertial pos="0 0 0" mass="8" diaginertia="1e-09 1e-09 1e-09"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="thrust_x" class="/" gear="1" joint="bus_x"/>
    <motor name="thrust_y" class="/" gear="1" joint="bus_y"/>
    <motor name="torque_z" class="/" gear="1" joint="bus_theta"/>
  </actuator>
  <sensor>
    <force name="left_mount_force" site="left_mount_site"/>
    <torque name="left_mount_torque" site="left_mount_site"/>
    <force name="right_mount_force" site="right_mount_site"/>
    <torque name="right_mount_torque" site="right_mount_site"/>
    <framepos name="bus_pos" objtype="site" objname="bus_centre"/>
    <jointpos name="bus_theta" joint="bus_theta"/>
    <actuatorfrc name="applied_thrust_x" actuator="thrust_x"/>
    <actuatorfrc name="applied_thrust_y" actuator="thrust_y"/>
    <actuatorfrc name="applied_torque_z" actuator="torque_z"/>
    <subtreecom name="system_com" body="world"/>
  </sensor>
</mujoco>
