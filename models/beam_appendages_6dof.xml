<mujoco model="beam_appendages_6dof">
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
      <geom name="bus_geom" class="/" type="box" contype="0" conaffinity="0" size="0.14 0.125 0.04" rgba="0.35 0.38 0.45 1"/>
      <site name="bus_centre" class="/" pos="0 0 0"/>
      <body name="left_mount" pos="-0.1 0 0">
        <site name="left_mount_site" class="/" pos="0 0 0"/>
        <body name="left_beam1" pos="-0 0 0" quat="0 0 0 1">
          <joint name="left_beam1_bend" class="/" type="hinge" axis="0 0 1" stiffness="7466.66666666667" damping="6.50147669513419"/>
          <joint name="left_beam1_flap" class="/" type="hinge" axis="0 1 0" stiffness="16800" damping="9.75221504270128"/>
          <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
          <geom name="left_beam1_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
          <body name="left_beam2" pos="0.375 0 0">
            <joint name="left_beam2_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
            <joint name="left_beam2_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
            <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
            <geom name="left_beam2_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
            <body name="left_beam3" pos="0.375 0 0">
              <joint name="left_beam3_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
              <joint name="left_beam3_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
              <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
              <geom name="left_beam3_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
              <body name="left_beam4" pos="0.375 0 0">
                <joint name="left_beam4_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
                <joint name="left_beam4_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
                <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
                <geom name="left_beam4_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
                <body name="left_beam5" pos="0.375 0 0">
                  <joint name="left_beam5_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
                  <joint name="left_beam5_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
                  <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
                  <geom name="left_beam5_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
                  <body name="left_beam6" pos="0.375 0 0">
                    <joint name="left_beam6_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
                    <joint name="left_beam6_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
                    <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
                    <geom name="left_beam6_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
                    <body name="left_beam7" pos="0.375 0 0">
                      <joint name="left_beam7_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
                      <joint name="left_beam7_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
                      <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
                      <geom name="left_beam7_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
                      <body name="left_beam8" pos="0.375 0 0">
                        <joint name="left_beam8_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
                        <joint name="left_beam8_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
                        <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
                        <geom name="left_beam8_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
                        <body name="left_tip" pos="0.375 0 0"/>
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
          <joint name="right_beam1_bend" class="/" type="hinge" axis="0 0 1" stiffness="7466.66666666667" damping="6.50147669513419"/>
          <joint name="right_beam1_flap" class="/" type="hinge" axis="0 1 0" stiffness="16800" damping="9.75221504270128"/>
          <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
          <geom name="right_beam1_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
          <body name="right_beam2" pos="0.375 0 0">
            <joint name="right_beam2_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
            <joint name="right_beam2_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
            <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
            <geom name="right_beam2_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
            <body name="right_beam3" pos="0.375 0 0">
              <joint name="right_beam3_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
              <joint name="right_beam3_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
              <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
              <geom name="right_beam3_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
              <body name="right_beam4" pos="0.375 0 0">
                <joint name="right_beam4_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
                <joint name="right_beam4_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
                <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
                <geom name="right_beam4_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
                <body name="right_beam5" pos="0.375 0 0">
                  <joint name="right_beam5_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
                  <joint name="right_beam5_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
                  <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
                  <geom name="right_beam5_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
                  <body name="right_beam6" pos="0.375 0 0">
                    <joint name="right_beam6_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
                    <joint name="right_beam6_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
                    <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
                    <geom name="right_beam6_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
                    <body name="right_beam7" pos="0.375 0 0">
                      <joint name="right_beam7_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
                      <joint name="right_beam7_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
                      <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
                      <geom name="right_beam7_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
                      <body name="right_beam8" pos="0.375 0 0">
                        <joint name="right_beam8_bend" class="/" type="hinge" axis="0 0 1" stiffness="3733.33333333333" damping="3.25073834756709"/>
                        <joint name="right_beam8_flap" class="/" type="hinge" axis="0 1 0" stiffness="8400" damping="4.87610752135064"/>
                        <inertial pos="0.1875 0 0" mass="0.6075" diaginertia="6.58125e-05 0.007164703125 0.007139390625"/>
                        <geom name="right_beam8_geom" class="/" type="box" contype="0" conaffinity="0" size="0.1875 0.01 0.015" mass="0" pos="0.1875 0 0" rgba="0.55 0.55 0.85 1"/>
                        <body name="right_tip" pos="0.375 0 0"/>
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
