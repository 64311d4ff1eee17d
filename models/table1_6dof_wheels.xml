<mujoco model="table1_6dof_wheels">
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
      <inertial pos="0 0 0" mass="46.4" fullinertia="2.99636266666667 1.99636266666667 3.99636266666667 0.4 -0.2 0.3"/>
      <geom name="bus_geom" class="/" type="box" contype="0" conaffinity="0" size="0.04 0.125 0.04" rgba="0.35 0.38 0.45 1"/>
      <site name="bus_centre" class="/" pos="0 0 0"/>
      <site name="bus_attach_left_top_upper" class="/" pos="0 0.125 0.125"/>
      <site name="bus_attach_left_top_lower" class="/" pos="0 0.125 -0.125"/>
      <site name="bus_attach_left_bottom_upper" class="/" pos="0 -0.125 0.125"/>
      <site name="bus_attach_left_bottom_lower" class="/" pos="0 -0.125 -0.125"/>
      <site name="bus_attach_right_top_upper" class="/" pos="0 0.125 0.125"/>
      <site name="bus_attach_right_top_lower" class="/" pos="0 0.125 -0.125"/>
      <site name="bus_attach_right_bottom_upper" class="/" pos="0 -0.125 0.125"/>
      <site name="bus_attach_right_bottom_lower" class="/" pos="0 -0.125 -0.125"/>
      <body name="wheel_0_rotor" pos="0 0 0" quat="0.888073833977115 0 0.459700843380983 0">
        <joint name="wheel_0_spin" class="/" type="hinge" axis="0 0 1"/>
        <inertial pos="0 0 0" mass="0.9" diaginertia="0.000682 0.000682 0.001364"/>
        <geom name="wheel_0_rotor_geom" class="/" type="cylinder" contype="0" conaffinity="0" size="0.035 0.005" rgba="0.8 0.8 0.2 1"/>
      </body>
      <body name="wheel_1_rotor" pos="0 0 0" quat="0.888073833977115 -0.459700843380983 2.8148558320593e-17 0">
        <joint name="wheel_1_spin" class="/" type="hinge" axis="0 0 1"/>
        <inertial pos="0 0 0" mass="0.9" diaginertia="0.000682 0.000682 0.001364"/>
        <geom name="wheel_1_rotor_geom" class="/" type="cylinder" contype="0" conaffinity="0" size="0.035 0.005" rgba="0.8 0.8 0.2 1"/>
      </body>
      <body name="wheel_2_rotor" pos="0 0 0" quat="0.888073833977115 -5.6297116641186e-17 -0.459700843380983 0">
        <joint name="wheel_2_spin" class="/" type="hinge" axis="0 0 1"/>
        <inertial pos="0 0 0" mass="0.9" diaginertia="0.000682 0.000682 0.001364"/>
        <geom name="wheel_2_rotor_geom" class="/" type="cylinder" contype="0" conaffinity="0" size="0.035 0.005" rgba="0.8 0.8 0.2 1"/>
      </body>
      <body name="wheel_3_rotor" pos="0 0 0" quat="0.888073833977115 0.459700843380983 -8.44456749617789e-17 0">
        <joint name="wheel_3_spin" class="/" type="hinge" axis="0 0 1"/>
        <inertial pos="0 0 0" mass="0.9" diaginertia="0.000682 0.000682 0.001364"/>
        <geom name="wheel_3_rotor_geom" class="/" type="cylinder" contype="0" conaffinity="0" size="0.035 0.005" rgba="0.8 0.8 0.2 1"/>
      </body>
    </body>
    <body name="left_n1_top" pos="-0.25 0.125 0">
      <freejoint name="left_n1_top_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="left_n1_top_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="left_n1_top_upper" class="/" pos="0 0 0.125"/>
      <site name="left_n1_top_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="left_n1_bottom" pos="-0.25 -0.125 0">
      <freejoint name="left_n1_bottom_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="left_n1_bottom_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="left_n1_bottom_upper" class="/" pos="0 0 0.125"/>
      <site name="left_n1_bottom_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="left_n2_top" pos="-0.5 0.125 0">
      <freejoint name="left_n2_top_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="left_n2_top_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="left_n2_top_upper" class="/" pos="0 0 0.125"/>
      <site name="left_n2_top_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="left_n2_bottom" pos="-0.5 -0.125 0">
      <freejoint name="left_n2_bottom_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="left_n2_bottom_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="left_n2_bottom_upper" class="/" pos="0 0 0.125"/>
      <site name="left_n2_bottom_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="left_n3_top" pos="-0.75 0.125 0">
      <freejoint name="left_n3_top_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="left_n3_top_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="left_n3_top_upper" class="/" pos="0 0 0.125"/>
      <site name="left_n3_top_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="left_n3_bottom" pos="-0.75 -0.125 0">
      <freejoint name="left_n3_bottom_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="left_n3_bottom_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="left_n3_bottom_upper" class="/" pos="0 0 0.125"/>
      <site name="left_n3_bottom_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="left_n4_top" pos="-1 0.125 0">
      <freejoint name="left_n4_top_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="left_n4_top_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="left_n4_top_upper" class="/" pos="0 0 0.125"/>
      <site name="left_n4_top_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="left_n4_bottom" pos="-1 -0.125 0">
      <freejoint name="left_n4_bottom_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="left_n4_bottom_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="left_n4_bottom_upper" class="/" pos="0 0 0.125"/>
      <site name="left_n4_bottom_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="left_n5_top" pos="-1.25 0.125 0">
      <freejoint name="left_n5_top_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="left_n5_top_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="left_n5_top_upper" class="/" pos="0 0 0.125"/>
      <site name="left_n5_top_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="left_n5_bottom" pos="-1.25 -0.125 0">
      <freejoint name="left_n5_bottom_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="left_n5_bottom_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="left_n5_bottom_upper" class="/" pos="0 0 0.125"/>
      <site name="left_n5_bottom_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="right_n1_top" pos="0.25 0.125 0">
      <freejoint name="right_n1_top_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="right_n1_top_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="right_n1_top_upper" class="/" pos="0 0 0.125"/>
      <site name="right_n1_top_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="right_n1_bottom" pos="0.25 -0.125 0">
      <freejoint name="right_n1_bottom_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="right_n1_bottom_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="right_n1_bottom_upper" class="/" pos="0 0 0.125"/>
      <site name="right_n1_bottom_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="right_n2_top" pos="0.5 0.125 0">
      <freejoint name="right_n2_top_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="right_n2_top_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="right_n2_top_upper" class="/" pos="0 0 0.125"/>
      <site name="right_n2_top_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="right_n2_bottom" pos="0.5 -0.125 0">
      <freejoint name="right_n2_bottom_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="right_n2_bottom_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="right_n2_bottom_upper" class="/" pos="0 0 0.125"/>
      <site name="right_n2_bottom_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="right_n3_top" pos="0.75 0.125 0">
      <freejoint name="right_n3_top_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="right_n3_top_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="right_n3_top_upper" class="/" pos="0 0 0.125"/>
      <site name="right_n3_top_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="right_n3_bottom" pos="0.75 -0.125 0">
      <freejoint name="right_n3_bottom_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="right_n3_bottom_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="right_n3_bottom_upper" class="/" pos="0 0 0.125"/>
      <site name="right_n3_bottom_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="right_n4_top" pos="1 0.125 0">
      <freejoint name="right_n4_top_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="right_n4_top_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="right_n4_top_upper" class="/" pos="0 0 0.125"/>
      <site name="right_n4_top_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="right_n4_bottom" pos="1 -0.125 0">
      <freejoint name="right_n4_bottom_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="right_n4_bottom_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="right_n4_bottom_upper" class="/" pos="0 0 0.125"/>
      <site name="right_n4_bottom_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="right_n5_top" pos="1.25 0.125 0">
      <freejoint name="right_n5_top_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="right_n5_top_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="right_n5_top_upper" class="/" pos="0 0 0.125"/>
      <site name="right_n5_top_lower" class="/" pos="0 0 -0.125"/>
    </body>
    <body name="right_n5_bottom" pos="1.25 -0.125 0">
      <freejoint name="right_n5_bottom_free"/>
      <inertial pos="0 0 0" mass="0.2" diaginertia="0.003125 0.003125 1e-09"/>
      <geom name="right_n5_bottom_geom" class="/" type="capsule" contype="0" conaffinity="0" size="0.02" fromto="0 0 -0.125 0 0 0.125" rgba="0.95 0.65 0.15 1"/>
      <site name="right_n5_bottom_upper" class="/" pos="0 0 0.125"/>
      <site name="right_n5_bottom_lower" class="/" pos="0 0 -0.125"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="left_upper_kx_0_1_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="bus_attach_left_top_upper"/>
      <site site="left_n1_top_upper"/>
    </spatial>
    <spatial name="left_upper_kx_0_1_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="bus_attach_left_bottom_upper"/>
      <site site="left_n1_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_kd_0_1_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="bus_attach_left_bottom_upper"/>
      <site site="left_n1_top_upper"/>
    </spatial>
    <spatial name="left_upper_kd_0_1_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="bus_attach_left_top_upper"/>
      <site site="left_n1_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_ky_1" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="left_n1_top_upper"/>
      <site site="left_n1_bottom_upper"/>
    </spatial>
    <spatial name="left_lower_kx_0_1_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="bus_attach_left_top_lower"/>
      <site site="left_n1_top_lower"/>
    </spatial>
    <spatial name="left_lower_kx_0_1_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="bus_attach_left_bottom_lower"/>
      <site site="left_n1_bottom_lower"/>
    </spatial>
    <spatial name="left_lower_kd_0_1_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="bus_attach_left_bottom_lower"/>
      <site site="left_n1_top_lower"/>
    </spatial>
    <spatial name="left_lower_kd_0_1_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="bus_attach_left_top_lower"/>
      <site site="left_n1_bottom_lower"/>
    </spatial>
    <spatial name="left_lower_ky_1" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="left_n1_top_lower"/>
      <site site="left_n1_bottom_lower"/>
    </spatial>
    <spatial name="left_wx_0_1_top_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="bus_attach_left_top_upper"/>
      <site site="left_n1_top_lower"/>
    </spatial>
    <spatial name="left_wx_0_1_top_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="bus_attach_left_top_lower"/>
      <site site="left_n1_top_upper"/>
    </spatial>
    <spatial name="left_wx_0_1_bottom_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="bus_attach_left_bottom_upper"/>
      <site site="left_n1_bottom_lower"/>
    </spatial>
    <spatial name="left_wx_0_1_bottom_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="bus_attach_left_bottom_lower"/>
      <site site="left_n1_bottom_upper"/>
    </spatial>
    <spatial name="left_wy_1_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="left_n1_top_upper"/>
      <site site="left_n1_bottom_lower"/>
    </spatial>
    <spatial name="left_wy_1_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="left_n1_top_lower"/>
      <site site="left_n1_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_kx_1_2_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n1_top_upper"/>
      <site site="left_n2_top_upper"/>
    </spatial>
    <spatial name="left_upper_kx_1_2_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n1_bottom_upper"/>
      <site site="left_n2_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_kd_1_2_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n1_bottom_upper"/>
      <site site="left_n2_top_upper"/>
    </spatial>
    <spatial name="left_upper_kd_1_2_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n1_top_upper"/>
      <site site="left_n2_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_ky_2" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="left_n2_top_upper"/>
      <site site="left_n2_bottom_upper"/>
    </spatial>
    <spatial name="left_lower_kx_1_2_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n1_top_lower"/>
      <site site="left_n2_top_lower"/>
    </spatial>
    <spatial name="left_lower_kx_1_2_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n1_bottom_lower"/>
      <site site="left_n2_bottom_lower"/>
    </spatial>
    <spatial name="left_lower_kd_1_2_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n1_bottom_lower"/>
      <site site="left_n2_top_lower"/>
    </spatial>
    <spatial name="left_lower_kd_1_2_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n1_top_lower"/>
      <site site="left_n2_bottom_lower"/>
    </spatial>
    <spatial name="left_lower_ky_2" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="left_n2_top_lower"/>
      <site site="left_n2_bottom_lower"/>
    </spatial>
    <spatial name="left_wx_1_2_top_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n1_top_upper"/>
      <site site="left_n2_top_lower"/>
    </spatial>
    <spatial name="left_wx_1_2_top_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n1_top_lower"/>
      <site site="left_n2_top_upper"/>
    </spatial>
    <spatial name="left_wx_1_2_bottom_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n1_bottom_upper"/>
      <site site="left_n2_bottom_lower"/>
    </spatial>
    <spatial name="left_wx_1_2_bottom_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n1_bottom_lower"/>
      <site site="left_n2_bottom_upper"/>
    </spatial>
    <spatial name="left_wy_2_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="left_n2_top_upper"/>
      <site site="left_n2_bottom_lower"/>
    </spatial>
    <spatial name="left_wy_2_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="left_n2_top_lower"/>
      <site site="left_n2_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_kx_2_3_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n2_top_upper"/>
      <site site="left_n3_top_upper"/>
    </spatial>
    <spatial name="left_upper_kx_2_3_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n2_bottom_upper"/>
      <site site="left_n3_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_kd_2_3_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n2_bottom_upper"/>
      <site site="left_n3_top_upper"/>
    </spatial>
    <spatial name="left_upper_kd_2_3_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n2_top_upper"/>
      <site site="left_n3_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_ky_3" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="left_n3_top_upper"/>
      <site site="left_n3_bottom_upper"/>
    </spatial>
    <spatial name="left_lower_kx_2_3_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n2_top_lower"/>
      <site site="left_n3_top_lower"/>
    </spatial>
    <spatial name="left_lower_kx_2_3_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n2_bottom_lower"/>
      <site site="left_n3_bottom_lower"/>
    </spatial>
    <spatial name="left_lower_kd_2_3_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n2_bottom_lower"/>
      <site site="left_n3_top_lower"/>
    </spatial>
    <spatial name="left_lower_kd_2_3_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n2_top_lower"/>
      <site site="left_n3_bottom_lower"/>
    </spatial>
    <spatial name="left_lower_ky_3" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="left_n3_top_lower"/>
      <site site="left_n3_bottom_lower"/>
    </spatial>
    <spatial name="left_wx_2_3_top_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n2_top_upper"/>
      <site site="left_n3_top_lower"/>
    </spatial>
    <spatial name="left_wx_2_3_top_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n2_top_lower"/>
      <site site="left_n3_top_upper"/>
    </spatial>
    <spatial name="left_wx_2_3_bottom_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n2_bottom_upper"/>
      <site site="left_n3_bottom_lower"/>
    </spatial>
    <spatial name="left_wx_2_3_bottom_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n2_bottom_lower"/>
      <site site="left_n3_bottom_upper"/>
    </spatial>
    <spatial name="left_wy_3_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="left_n3_top_upper"/>
      <site site="left_n3_bottom_lower"/>
    </spatial>
    <spatial name="left_wy_3_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="left_n3_top_lower"/>
      <site site="left_n3_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_kx_3_4_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n3_top_upper"/>
      <site site="left_n4_top_upper"/>
    </spatial>
    <spatial name="left_upper_kx_3_4_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n3_bottom_upper"/>
      <site site="left_n4_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_kd_3_4_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n3_bottom_upper"/>
      <site site="left_n4_top_upper"/>
    </spatial>
    <spatial name="left_upper_kd_3_4_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n3_top_upper"/>
      <site site="left_n4_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_ky_4" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="left_n4_top_upper"/>
      <site site="left_n4_bottom_upper"/>
    </spatial>
    <spatial name="left_lower_kx_3_4_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n3_top_lower"/>
      <site site="left_n4_top_lower"/>
    </spatial>
    <spatial name="left_lower_kx_3_4_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n3_bottom_lower"/>
      <site site="left_n4_bottom_lower"/>
    </spatial>
    <spatial name="left_lower_kd_3_4_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n3_bottom_lower"/>
      <site site="left_n4_top_lower"/>
    </spatial>
    <spatial name="left_lower_kd_3_4_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n3_top_lower"/>
      <site site="left_n4_bottom_lower"/>
    </spatial>
    <spatial name="left_lower_ky_4" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="left_n4_top_lower"/>
      <site site="left_n4_bottom_lower"/>
    </spatial>
    <spatial name="left_wx_3_4_top_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n3_top_upper"/>
      <site site="left_n4_top_lower"/>
    </spatial>
    <spatial name="left_wx_3_4_top_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n3_top_lower"/>
      <site site="left_n4_top_upper"/>
    </spatial>
    <spatial name="left_wx_3_4_bottom_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n3_bottom_upper"/>
      <site site="left_n4_bottom_lower"/>
    </spatial>
    <spatial name="left_wx_3_4_bottom_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n3_bottom_lower"/>
      <site site="left_n4_bottom_upper"/>
    </spatial>
    <spatial name="left_wy_4_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="left_n4_top_upper"/>
      <site site="left_n4_bottom_lower"/>
    </spatial>
    <spatial name="left_wy_4_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="left_n4_top_lower"/>
      <site site="left_n4_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_kx_4_5_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n4_top_upper"/>
      <site site="left_n5_top_upper"/>
    </spatial>
    <spatial name="left_upper_kx_4_5_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n4_bottom_upper"/>
      <site site="left_n5_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_kd_4_5_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n4_bottom_upper"/>
      <site site="left_n5_top_upper"/>
    </spatial>
    <spatial name="left_upper_kd_4_5_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n4_top_upper"/>
      <site site="left_n5_bottom_upper"/>
    </spatial>
    <spatial name="left_upper_ky_5" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="left_n5_top_upper"/>
      <site site="left_n5_bottom_upper"/>
    </spatial>
    <spatial name="left_lower_kx_4_5_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n4_top_lower"/>
      <site site="left_n5_top_lower"/>
    </spatial>
    <spatial name="left_lower_kx_4_5_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="left_n4_bottom_lower"/>
      <site site="left_n5_bottom_lower"/>
    </spatial>
    <spatial name="left_lower_kd_4_5_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n4_bottom_lower"/>
      <site site="left_n5_top_lower"/>
    </spatial>
    <spatial name="left_lower_kd_4_5_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="left_n4_top_lower"/>
      <site site="left_n5_bottom_lower"/>
    </spatial>
    <spatial name="left_lower_ky_5" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="left_n5_top_lower"/>
      <site site="left_n5_bottom_lower"/>
    </spatial>
    <spatial name="left_wx_4_5_top_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n4_top_upper"/>
      <site site="left_n5_top_lower"/>
    </spatial>
    <spatial name="left_wx_4_5_top_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n4_top_lower"/>
      <site site="left_n5_top_upper"/>
    </spatial>
    <spatial name="left_wx_4_5_bottom_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n4_bottom_upper"/>
      <site site="left_n5_bottom_lower"/>
    </spatial>
    <spatial name="left_wx_4_5_bottom_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="left_n4_bottom_lower"/>
      <site site="left_n5_bottom_upper"/>
    </spatial>
    <spatial name="left_wy_5_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="left_n5_top_upper"/>
      <site site="left_n5_bottom_lower"/>
    </spatial>
    <spatial name="left_wy_5_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="left_n5_top_lower"/>
      <site site="left_n5_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_kx_0_1_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="bus_attach_right_top_upper"/>
      <site site="right_n1_top_upper"/>
    </spatial>
    <spatial name="right_upper_kx_0_1_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="bus_attach_right_bottom_upper"/>
      <site site="right_n1_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_kd_0_1_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="bus_attach_right_bottom_upper"/>
      <site site="right_n1_top_upper"/>
    </spatial>
    <spatial name="right_upper_kd_0_1_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="bus_attach_right_top_upper"/>
      <site site="right_n1_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_ky_1" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="right_n1_top_upper"/>
      <site site="right_n1_bottom_upper"/>
    </spatial>
    <spatial name="right_lower_kx_0_1_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="bus_attach_right_top_lower"/>
      <site site="right_n1_top_lower"/>
    </spatial>
    <spatial name="right_lower_kx_0_1_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="bus_attach_right_bottom_lower"/>
      <site site="right_n1_bottom_lower"/>
    </spatial>
    <spatial name="right_lower_kd_0_1_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="bus_attach_right_bottom_lower"/>
      <site site="right_n1_top_lower"/>
    </spatial>
    <spatial name="right_lower_kd_0_1_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="bus_attach_right_top_lower"/>
      <site site="right_n1_bottom_lower"/>
    </spatial>
    <spatial name="right_lower_ky_1" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="right_n1_top_lower"/>
      <site site="right_n1_bottom_lower"/>
    </spatial>
    <spatial name="right_wx_0_1_top_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="bus_attach_right_top_upper"/>
      <site site="right_n1_top_lower"/>
    </spatial>
    <spatial name="right_wx_0_1_top_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="bus_attach_right_top_lower"/>
      <site site="right_n1_top_upper"/>
    </spatial>
    <spatial name="right_wx_0_1_bottom_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="bus_attach_right_bottom_upper"/>
      <site site="right_n1_bottom_lower"/>
    </spatial>
    <spatial name="right_wx_0_1_bottom_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="bus_attach_right_bottom_lower"/>
      <site site="right_n1_bottom_upper"/>
    </spatial>
    <spatial name="right_wy_1_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="right_n1_top_upper"/>
      <site site="right_n1_bottom_lower"/>
    </spatial>
    <spatial name="right_wy_1_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="right_n1_top_lower"/>
      <site site="right_n1_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_kx_1_2_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n1_top_upper"/>
      <site site="right_n2_top_upper"/>
    </spatial>
    <spatial name="right_upper_kx_1_2_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n1_bottom_upper"/>
      <site site="right_n2_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_kd_1_2_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n1_bottom_upper"/>
      <site site="right_n2_top_upper"/>
    </spatial>
    <spatial name="right_upper_kd_1_2_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n1_top_upper"/>
      <site site="right_n2_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_ky_2" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="right_n2_top_upper"/>
      <site site="right_n2_bottom_upper"/>
    </spatial>
    <spatial name="right_lower_kx_1_2_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n1_top_lower"/>
      <site site="right_n2_top_lower"/>
    </spatial>
    <spatial name="right_lower_kx_1_2_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n1_bottom_lower"/>
      <site site="right_n2_bottom_lower"/>
    </spatial>
    <spatial name="right_lower_kd_1_2_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n1_bottom_lower"/>
      <site site="right_n2_top_lower"/>
    </spatial>
    <spatial name="right_lower_kd_1_2_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n1_top_lower"/>
      <site site="right_n2_bottom_lower"/>
    </spatial>
    <spatial name="right_lower_ky_2" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="right_n2_top_lower"/>
      <site site="right_n2_bottom_lower"/>
    </spatial>
    <spatial name="right_wx_1_2_top_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n1_top_upper"/>
      <site site="right_n2_top_lower"/>
    </spatial>
    <spatial name="right_wx_1_2_top_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n1_top_lower"/>
      <site site="right_n2_top_upper"/>
    </spatial>
    <spatial name="right_wx_1_2_bottom_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n1_bottom_upper"/>
      <site site="right_n2_bottom_lower"/>
    </spatial>
    <spatial name="right_wx_1_2_bottom_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n1_bottom_lower"/>
      <site site="right_n2_bottom_upper"/>
    </spatial>
    <spatial name="right_wy_2_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="right_n2_top_upper"/>
      <site site="right_n2_bottom_lower"/>
    </spatial>
    <spatial name="right_wy_2_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="right_n2_top_lower"/>
      <site site="right_n2_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_kx_2_3_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n2_top_upper"/>
      <site site="right_n3_top_upper"/>
    </spatial>
    <spatial name="right_upper_kx_2_3_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n2_bottom_upper"/>
      <site site="right_n3_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_kd_2_3_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n2_bottom_upper"/>
      <site site="right_n3_top_upper"/>
    </spatial>
    <spatial name="right_upper_kd_2_3_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n2_top_upper"/>
      <site site="right_n3_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_ky_3" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="right_n3_top_upper"/>
      <site site="right_n3_bottom_upper"/>
    </spatial>
    <spatial name="right_lower_kx_2_3_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n2_top_lower"/>
      <site site="right_n3_top_lower"/>
    </spatial>
    <spatial name="right_lower_kx_2_3_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n2_bottom_lower"/>
      <site site="right_n3_bottom_lower"/>
    </spatial>
    <spatial name="right_lower_kd_2_3_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n2_bottom_lower"/>
      <site site="right_n3_top_lower"/>
    </spatial>
    <spatial name="right_lower_kd_2_3_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n2_top_lower"/>
      <site site="right_n3_bottom_lower"/>
    </spatial>
    <spatial name="right_lower_ky_3" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="right_n3_top_lower"/>
      <site site="right_n3_bottom_lower"/>
    </spatial>
    <spatial name="right_wx_2_3_top_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n2_top_upper"/>
      <site site="right_n3_top_lower"/>
    </spatial>
    <spatial name="right_wx_2_3_top_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n2_top_lower"/>
      <site site="right_n3_top_upper"/>
    </spatial>
    <spatial name="right_wx_2_3_bottom_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n2_bottom_upper"/>
      <site site="right_n3_bottom_lower"/>
    </spatial>
    <spatial name="right_wx_2_3_bottom_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n2_bottom_lower"/>
      <site site="right_n3_bottom_upper"/>
    </spatial>
    <spatial name="right_wy_3_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="right_n3_top_upper"/>
      <site site="right_n3_bottom_lower"/>
    </spatial>
    <spatial name="right_wy_3_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="right_n3_top_lower"/>
      <site site="right_n3_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_kx_3_4_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n3_top_upper"/>
      <site site="right_n4_top_upper"/>
    </spatial>
    <spatial name="right_upper_kx_3_4_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n3_bottom_upper"/>
      <site site="right_n4_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_kd_3_4_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n3_bottom_upper"/>
      <site site="right_n4_top_upper"/>
    </spatial>
    <spatial name="right_upper_kd_3_4_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n3_top_upper"/>
      <site site="right_n4_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_ky_4" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="right_n4_top_upper"/>
      <site site="right_n4_bottom_upper"/>
    </spatial>
    <spatial name="right_lower_kx_3_4_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n3_top_lower"/>
      <site site="right_n4_top_lower"/>
    </spatial>
    <spatial name="right_lower_kx_3_4_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n3_bottom_lower"/>
      <site site="right_n4_bottom_lower"/>
    </spatial>
    <spatial name="right_lower_kd_3_4_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n3_bottom_lower"/>
      <site site="right_n4_top_lower"/>
    </spatial>
    <spatial name="right_lower_kd_3_4_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n3_top_lower"/>
      <site site="right_n4_bottom_lower"/>
    </spatial>
    <spatial name="right_lower_ky_4" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="right_n4_top_lower"/>
      <site site="right_n4_bottom_lower"/>
    </spatial>
    <spatial name="right_wx_3_4_top_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n3_top_upper"/>
      <site site="right_n4_top_lower"/>
    </spatial>
    <spatial name="right_wx_3_4_top_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n3_top_lower"/>
      <site site="right_n4_top_upper"/>
    </spatial>
    <spatial name="right_wx_3_4_bottom_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n3_bottom_upper"/>
      <site site="right_n4_bottom_lower"/>
    </spatial>
    <spatial name="right_wx_3_4_bottom_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n3_bottom_lower"/>
      <site site="right_n4_bottom_upper"/>
    </spatial>
    <spatial name="right_wy_4_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="right_n4_top_upper"/>
      <site site="right_n4_bottom_lower"/>
    </spatial>
    <spatial name="right_wy_4_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="right_n4_top_lower"/>
      <site site="right_n4_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_kx_4_5_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n4_top_upper"/>
      <site site="right_n5_top_upper"/>
    </spatial>
    <spatial name="right_upper_kx_4_5_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n4_bottom_upper"/>
      <site site="right_n5_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_kd_4_5_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n4_bottom_upper"/>
      <site site="right_n5_top_upper"/>
    </spatial>
    <spatial name="right_upper_kd_4_5_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n4_top_upper"/>
      <site site="right_n5_bottom_upper"/>
    </spatial>
    <spatial name="right_upper_ky_5" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="right_n5_top_upper"/>
      <site site="right_n5_bottom_upper"/>
    </spatial>
    <spatial name="right_lower_kx_4_5_top" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n4_top_lower"/>
      <site site="right_n5_top_lower"/>
    </spatial>
    <spatial name="right_lower_kx_4_5_bottom" class="/" springlength="0.25" width="0.004" stiffness="2500" damping="0.714285714285714" rgba="0.25 0.55 0.95 1">
      <site site="right_n4_bottom_lower"/>
      <site site="right_n5_bottom_lower"/>
    </spatial>
    <spatial name="right_lower_kd_4_5_up" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n4_bottom_lower"/>
      <site site="right_n5_top_lower"/>
    </spatial>
    <spatial name="right_lower_kd_4_5_down" class="/" springlength="0.353553390593274" width="0.004" stiffness="5000" damping="1" rgba="0.85 0.3 0.3 1">
      <site site="right_n4_top_lower"/>
      <site site="right_n5_bottom_lower"/>
    </spatial>
    <spatial name="right_lower_ky_5" class="/" springlength="0.25" width="0.004" stiffness="3000" damping="0.75" rgba="0.3 0.8 0.4 1">
      <site site="right_n5_top_lower"/>
      <site site="right_n5_bottom_lower"/>
    </spatial>
    <spatial name="right_wx_4_5_top_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n4_top_upper"/>
      <site site="right_n5_top_lower"/>
    </spatial>
    <spatial name="right_wx_4_5_top_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n4_top_lower"/>
      <site site="right_n5_top_upper"/>
    </spatial>
    <spatial name="right_wx_4_5_bottom_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n4_bottom_upper"/>
      <site site="right_n5_bottom_lower"/>
    </spatial>
    <spatial name="right_wx_4_5_bottom_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.571428571428571" rgba="0.6 0.4 0.8 1">
      <site site="right_n4_bottom_lower"/>
      <site site="right_n5_bottom_upper"/>
    </spatial>
    <spatial name="right_wy_5_upper" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="right_n5_top_upper"/>
      <site site="right_n5_bottom_lower"/>
    </spatial>
    <spatial name="right_wy_5_lower" class="/" springlength="0.353553390593274" width="0.004" stiffness="2000" damping="0.5" rgba="0.6 0.6 0.6 1">
      <site site="right_n5_top_lower"/>
      <site site="right_n5_bottom_upper"/>
    </spatial>
  </tendon>
  <actuator>
    <motor name="force_x" class="/" gear="1 0 0 0 0 0" site="bus_centre" refsite="world_frame"/>
    <motor name="force_y" class="/" gear="0 1 0 0 0 0" site="bus_centre" refsite="world_frame"/>
    <motor name="force_z" class="/" gear="0 0 1 0 0 0" site="bus_centre" refsite="world_frame"/>
    <motor name="torque_x" class="/" gear="0 0 0 1 0 0" site="bus_centre" refsite="world_frame"/>
    <motor name="torque_y" class="/" gear="0 0 0 0 1 0" site="bus_centre" refsite="world_frame"/>
    <motor name="torque_z" class="/" gear="0 0 0 0 0 1" site="bus_centre" refsite="world_frame"/>
    <motor name="wheel_0_motor" class="/" ctrlrange="-0.1 0.1" ctrllimited="true" gear="1" joint="wheel_0_spin"/>
    <motor name="wheel_1_motor" class="/" ctrlrange="-0.1 0.1" ctrllimited="true" gear="1" joint="wheel_1_spin"/>
    <motor name="wheel_2_motor" class="/" ctrlrange="-0.1 0.1" ctrllimited="true" gear="1" joint="wheel_2_spin"/>
    <motor name="wheel_3_motor" class="/" ctrlrange="-0.1 0.1" ctrllimited="true" gear="1" joint="wheel_3_spin"/>
  </actuator>
  <sensor>
    <jointvel name="wheel_0_speed" joint="wheel_0_spin"/>
    <actuatorfrc name="wheel_0_torque" actuator="wheel_0_motor"/>
    <jointvel name="wheel_1_speed" joint="wheel_1_spin"/>
    <actuatorfrc name="wheel_1_torque" actuator="wheel_1_motor"/>
    <jointvel name="wheel_2_speed" joint="wheel_2_spin"/>
    <actuatorfrc name="wheel_2_torque" actuator="wheel_2_motor"/>
    <jointvel name="wheel_3_speed" joint="wheel_3_spin"/>
    <actuatorfrc name="wheel_3_torque" actuator="wheel_3_motor"/>
    <framepos name="bus_pos" objtype="site" objname="bus_centre"/>
    <framequat name="bus_quat" objtype="site" objname="bus_centre"/>
    <actuatorfrc name="applied_force_x" actuator="force_x"/>
    <actuatorfrc name="applied_force_y" actuator="force_y"/>
    <actuatorfrc name="applied_force_z" actuator="force_z"/>
    <actuatorfrc name="applied_torque_x" actuator="torque_x"/>
    <actuatorfrc name="applied_torque_y" actuator="torque_y"/>
    <actuatorfrc name="applied_torque_z" actuator="torque_z"/>
    <subtreecom name="system_com" body="world"/>
    <tendonpos name="left_upper_kx_0_1_top_length" tendon="left_upper_kx_0_1_top"/>
    <tendonvel name="left_upper_kx_0_1_top_rate" tendon="left_upper_kx_0_1_top"/>
    <framepos name="left_upper_kx_0_1_top_vector" objtype="site" objname="left_n1_top_upper" reftype="site" refname="bus_attach_left_top_upper"/>
    <tendonpos name="left_upper_kx_0_1_bottom_length" tendon="left_upper_kx_0_1_bottom"/>
    <tendonvel name="left_upper_kx_0_1_bottom_rate" tendon="left_upper_kx_0_1_bottom"/>
    <framepos name="left_upper_kx_0_1_bottom_vector" objtype="site" objname="left_n1_bottom_upper" reftype="site" refname="bus_attach_left_bottom_upper"/>
    <tendonpos name="left_upper_kd_0_1_up_length" tendon="left_upper_kd_0_1_up"/>
    <tendonvel name="left_upper_kd_0_1_up_rate" tendon="left_upper_kd_0_1_up"/>
    <framepos name="left_upper_kd_0_1_up_vector" objtype="site" objname="left_n1_top_upper" reftype="site" refname="bus_attach_left_bottom_upper"/>
    <tendonpos name="left_upper_kd_0_1_down_length" tendon="left_upper_kd_0_1_down"/>
    <tendonvel name="left_upper_kd_0_1_down_rate" tendon="left_upper_kd_0_1_down"/>
    <framepos name="left_upper_kd_0_1_down_vector" objtype="site" objname="left_n1_bottom_upper" reftype="site" refname="bus_attach_left_top_upper"/>
    <tendonpos name="left_lower_kx_0_1_top_length" tendon="left_lower_kx_0_1_top"/>
    <tendonvel name="left_lower_kx_0_1_top_rate" tendon="left_lower_kx_0_1_top"/>
    <framepos name="left_lower_kx_0_1_top_vector" objtype="site" objname="left_n1_top_lower" reftype="site" refname="bus_attach_left_top_lower"/>
    <tendonpos name="left_lower_kx_0_1_bottom_length" tendon="left_lower_kx_0_1_bottom"/>
    <tendonvel name="left_lower_kx_0_1_bottom_rate" tendon="left_lower_kx_0_1_bottom"/>
    <framepos name="left_lower_kx_0_1_bottom_vector" objtype="site" objname="left_n1_bottom_lower" reftype="site" refname="bus_attach_left_bottom_lower"/>
    <tendonpos name="left_lower_kd_0_1_up_length" tendon="left_lower_kd_0_1_up"/>
    <tendonvel name="left_lower_kd_0_1_up_rate" tendon="left_lower_kd_0_1_up"/>
    <framepos name="left_lower_kd_0_1_up_vector" objtype="site" objname="left_n1_top_lower" reftype="site" refname="bus_attach_left_bottom_lower"/>
    <tendonpos name="left_lower_kd_0_1_down_length" tendon="left_lower_kd_0_1_down"/>
    <tendonvel name="left_lower_kd_0_1_down_rate" tendon="left_lower_kd_0_1_down"/>
    <framepos name="left_lower_kd_0_1_down_vector" objtype="site" objname="left_n1_bottom_lower" reftype="site" refname="bus_attach_left_top_lower"/>
    <tendonpos name="left_wx_0_1_top_upper_length" tendon="left_wx_0_1_top_upper"/>
    <tendonvel name="left_wx_0_1_top_upper_rate" tendon="left_wx_0_1_top_upper"/>
    <framepos name="left_wx_0_1_top_upper_vector" objtype="site" objname="left_n1_top_lower" reftype="site" refname="bus_attach_left_top_upper"/>
    <tendonpos name="left_wx_0_1_top_lower_length" tendon="left_wx_0_1_top_lower"/>
    <tendonvel name="left_wx_0_1_top_lower_rate" tendon="left_wx_0_1_top_lower"/>
    <framepos name="left_wx_0_1_top_lower_vector" objtype="site" objname="left_n1_top_upper" reftype="site" refname="bus_attach_left_top_lower"/>
    <tendonpos name="left_wx_0_1_bottom_upper_length" tendon="left_wx_0_1_bottom_upper"/>
    <tendonvel name="left_wx_0_1_bottom_upper_rate" tendon="left_wx_0_1_bottom_upper"/>
    <framepos name="left_wx_0_1_bottom_upper_vector" objtype="site" objname="left_n1_bottom_lower" reftype="site" refname="bus_attach_left_bottom_upper"/>
    <tendonpos name="left_wx_0_1_bottom_lower_length" tendon="left_wx_0_1_bottom_lower"/>
    <tendonvel name="left_wx_0_1_bottom_lower_rate" tendon="left_wx_0_1_bottom_lower"/>
    <framepos name="left_wx_0_1_bottom_lower_vector" objtype="site" objname="left_n1_bottom_upper" reftype="site" refname="bus_attach_left_bottom_lower"/>
    <tendonpos name="right_upper_kx_0_1_top_length" tendon="right_upper_kx_0_1_top"/>
    <tendonvel name="right_upper_kx_0_1_top_rate" tendon="right_upper_kx_0_1_top"/>
    <framepos name="right_upper_kx_0_1_top_vector" objtype="site" objname="right_n1_top_upper" reftype="site" refname="bus_attach_right_top_upper"/>
    <tendonpos name="right_upper_kx_0_1_bottom_length" tendon="right_upper_kx_0_1_bottom"/>
    <tendonvel name="right_upper_kx_0_1_bottom_rate" tendon="right_upper_kx_0_1_bottom"/>
    <framepos name="right_upper_kx_0_1_bottom_vector" objtype="site" objname="right_n1_bottom_upper" reftype="site" refname="bus_attach_right_bottom_upper"/>
    <tendonpos name="right_upper_kd_0_1_up_length" tendon="right_upper_kd_0_1_up"/>
    <tendonvel name="right_upper_kd_0_1_up_rate" tendon="right_upper_kd_0_1_up"/>
    <framepos name="right_upper_kd_0_1_up_vector" objtype="site" objname="right_n1_top_upper" reftype="site" refname="bus_attach_right_bottom_upper"/>
    <tendonpos name="right_upper_kd_0_1_down_length" tendon="right_upper_kd_0_1_down"/>
    <tendonvel name="right_upper_kd_0_1_down_rate" tendon="right_upper_kd_0_1_down"/>
    <framepos name="right_upper_kd_0_1_down_vector" objtype="site" objname="right_n1_bottom_upper" reftype="site" refname="bus_attach_right_top_upper"/>
    <tendonpos name="right_lower_kx_0_1_top_length" tendon="right_lower_kx_0_1_top"/>
    <tendonvel name="right_lower_kx_0_1_top_rate" tendon="right_lower_kx_0_1_top"/>
    <framepos name="right_lower_kx_0_1_top_vector" objtype="site" objname="right_n1_top_lower" reftype="site" refname="bus_attach_right_top_lower"/>
    <tendonpos name="right_lower_kx_0_1_bottom_length" tendon="right_lower_kx_0_1_bottom"/>
    <tendonvel name="right_lower_kx_0_1_bottom_rate" tendon="right_lower_kx_0_1_bottom"/>
    <framepos name="right_lower_kx_0_1_bottom_vector" objtype="site" objname="right_n1_bottom_lower" reftype="site" refname="bus_attach_right_bottom_lower"/>
    <tendonpos name="right_lower_kd_0_1_up_length" tendon="right_lower_kd_0_1_up"/>
    <tendonvel name="right_lower_kd_0_1_up_rate" tendon="right_lower_kd_0_1_up"/>
    <framepos name="right_lower_kd_0_1_up_vector" objtype="site" objname="right_n1_top_lower" reftype="site" refname="bus_attach_right_bottom_lower"/>
    <tendonpos name="right_lower_kd_0_1_down_length" tendon="right_lower_kd_0_1_down"/>
    <tendonvel name="right_lower_kd_0_1_down_rate" tendon="right_lower_kd_0_1_down"/>
    <framepos name="right_lower_kd_0_1_down_vector" objtype="site" objname="right_n1_bottom_lower" reftype="site" refname="bus_attach_right_top_lower"/>
    <tendonpos name="right_wx_0_1_top_upper_length" tendon="right_wx_0_1_top_upper"/>
    <tendonvel name="right_wx_0_1_top_upper_rate" tendon="right_wx_0_1_top_upper"/>
    <framepos name="right_wx_0_1_top_upper_vector" objtype="site" objname="right_n1_top_lower" reftype="site" refname="bus_attach_right_top_upper"/>
    <tendonpos name="right_wx_0_1_top_lower_length" tendon="right_wx_0_1_top_lower"/>
    <tendonvel name="right_wx_0_1_top_lower_rate" tendon="right_wx_0_1_top_lower"/>
    <framepos name="right_wx_0_1_top_lower_vector" objtype="site" objname="right_n1_top_upper" reftype="site" refname="bus_attach_right_top_lower"/>
    <tendonpos name="right_wx_0_1_bottom_upper_length" tendon="right_wx_0_1_bottom_upper"/>
    <tendonvel name="right_wx_0_1_bottom_upper_rate" tendon="right_wx_0_1_bottom_upper"/>
    <framepos name="right_wx_0_1_bottom_upper_vector" objtype="site" objname="right_n1_bottom_lower" reftype="site" refname="bus_attach_right_bottom_upper"/>
    <tendonpos name="right_wx_0_1_bottom_lower_length" tendon="right_wx_0_1_bottom_lower"/>
    <tendonvel name="right_wx_0_1_bottom_lower_rate" tendon="right_wx_0_1_bottom_lower"/>
    <framepos name="right_wx_0_1_bottom_lower_vector" objtype="site" objname="right_n1_bottom_upper" reftype="site" refname="bus_attach_right_bottom_lower"/>
  </sensor>
</mujoco>
