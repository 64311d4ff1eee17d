<mujoco model="beam_appendages">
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
      <geom name="bus_geom" class="/" type="box" contype="0" conaffinity="0" size="0.14 0.125 0.04" rgba="0.35 0.38 0.45 1"/>
      <site name="bus_centre" class="/" pos="0 0 0"/>
      <body name="left_mount" pos="-0.1 0 0">
        <site name="left_mount_site" class="/" pos="0 0 0"/>
        <body name="left_beam1" pos="-0 0 0" quat="0 0 0 1">
          <joint name="left_beam1_bend" class="/" type="hinge" axis="0 0 1" stiffness="583.333333333333" damping="0.902982874324193"/>
          <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
          <geom name="left_beam1_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
          <body name="left_beam2" pos="0.25 0 0">
            <joint name="left_beam2_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
            <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
            <geom name="left_beam2_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
            <body name="left_beam3" pos="0.25 0 0">
              <joint name="left_beam3_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
              <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
              <geom name="left_beam3_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
              <body name="left_beam4" pos="0.25 0 0">
                <joint name="left_beam4_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
                <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
                <geom name="left_beam4_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
                <body name="left_beam5" pos="0.25 0 0">
                  <joint name="left_beam5_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
                  <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
                  <geom name="left_beam5_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
                  <body name="left_beam6" pos="0.25 0 0">
                    <joint name="left_beam6_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
                    <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
                    <geom name="left_beam6_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
                    <body name="left_beam7" pos="0.25 0 0">
                      <joint name="left_beam7_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
                      <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
                      <geom name="left_beam7_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
                      <body name="left_beam8" pos="0.25 0 0">
                        <joint name="left_beam8_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
                        <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
                        <geom name="left_beam8_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
                        <body name="left_tip" pos="0.25 0 0"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_mount" pos="0.1 0 0">
        <site name="right_mount_site" class="/" pos="0 0 0"/>
        <body name="right_beam1" pos="0 0 0">
          <joint name="right_beam1_bend" class="/" type="hinge" axis="0 0 1" stiffness="583.333333333333" damping="0.902982874324193"/>
          <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
          <geom name="right_beam1_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
          <body name="right_beam2" pos="0.25 0 0">
            <joint name="right_beam2_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
            <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
            <geom name="right_beam2_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
            <body name="right_beam3" pos="0.25 0 0">
              <joint name="right_beam3_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
              <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
              <geom name="right_beam3_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
              <body name="right_beam4" pos="0.25 0 0">
                <joint name="right_beam4_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
                <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
                <geom name="right_beam4_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
                <body name="right_beam5" pos="0.25 0 0">
                  <joint name="right_beam5_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
                  <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
                  <geom name="right_beam5_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
                  <body name="right_beam6" pos="0.25 0 0">
                    <joint name="right_beam6_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
                    <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
                    <geom name="right_beam6_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
                    <body name="right_beam7" pos="0.25 0 0">
                      <joint name="right_beam7_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
                      <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
                      <geom name="right_beam7_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
                      <body name="right_beam8" pos="0.25 0 0">
                        <joint name="right_beam8_bend" class="/" type="hinge" axis="0 0 1" stiffness="291.666666666667" damping="0.451491437162096"/>
                        <inertial pos="0.125 0 0" mass="0.3375" diaginertia="0.000281953125 0.0020390625 0.001758515625"/>
                        <geom name="right_beam8_geom" class="/" type="box" contype="0" conaffinity="0" size="0.125 0.0025 0.05" mass="0" pos="0.125 0 0" rgba="0.55 0.55 0.85 1"/>
                        <body name="right_tip" pos="0.25 0 0"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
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
