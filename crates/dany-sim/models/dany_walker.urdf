<?xml version="1.0"?>
<!--
  The Dany walker: the default robot of the Dany simulator (docs/robot.md).

  A small hobby-servo biped of 1.5 kg and about 0.34 m: a pelvis/torso of 0.5 kg and two legs
  of five revolute joints each, top to bottom hip roll (about +x), hip pitch (+y), knee (+y),
  ankle pitch (+y), ankle roll (+x). Hip roll and pitch axes meet at the hip point, ankle pitch
  and roll axes at the ankle point. Hips at (0, +-0.04, 0) in the pelvis frame; thigh and shank
  0.095 m; the sole 0.03 m below the ankle point; feet 0.10 x 0.06 m. All joint angles zero is
  the straight leg with the sole flat. SI units; x forward, y left, z up.

  Standard URDF: links (inertial, visual, collision) and joints (origin, axis, limit with effort
  [N m] and velocity [rad/s]). Each foot's collision geometry is only the three sensor balls, so
  MuJoCo and rapier see the same ground contacts.

  Dany extension (namespace "dany", ignored by other URDF readers):
    <dany:servo [joint="NAME"] stiffness="N m/rad" damping="N m s/rad" armature="kg m^2"/>
        Servo position loop and reflected rotor inertia. Without `joint` it sets the default of
        every joint; with `joint` it overrides that joint. The torque limit is the joint's
        <limit effort>, the speed limit its <limit velocity>.
    <dany:sensor name="NAME" link="FOOT" xyz="x y z" radius="m"/>
        A foot force sensor: xyz is the contact point on the sole in the foot link's frame [m];
        it is simulated as a solid ball of `radius` whose centre is `radius` above that point
        (the URDF collision sphere of the same place). Each foot needs at least three
        non-collinear sensors.
    <dany:home joint="NAME" position="rad"/>
        The home pose (slightly bent knees); joints not listed are at 0.
-->
<robot name="dany_walker" xmlns:dany="https://example.invalid/dany/urdf">

  <dany:servo stiffness="30.0" damping="0.5" armature="0.001"/>

  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00101667" ixy="0" ixz="0" iyy="0.000704167" iyz="0" izz="0.000520833"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.05 0.1 0.12"/></geometry>
    </visual>
  </link>

  <link name="left_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="7.5e-06" ixy="0" ixz="0" iyy="7.5e-06" iyz="0" izz="7.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </visual>
  </link>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.0475" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000132813" ixy="0" ixz="0" iyy="0.000124062" iyz="0" izz="3.125e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0475" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.095"/></geometry>
    </visual>
  </link>
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.0475" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000132813" ixy="0" ixz="0" iyy="0.000124062" iyz="0" izz="3.125e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0475" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.095"/></geometry>
    </visual>
  </link>
  <link name="left_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="7.5e-06" ixy="0" ixz="0" iyy="7.5e-06" iyz="0" izz="7.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </visual>
  </link>
  <link name="left_foot">
    <inertial>
      <origin xyz="0.01 0 -0.025" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="3.08333e-05" ixy="0" ixz="0" iyy="8.41667e-05" iyz="0" izz="0.000113333"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.01"/></geometry>
    </visual>
    <collision name="left_heel_sensor">
      <origin xyz="-0.035 0 -0.026" rpy="0 0 0"/>
      <geometry><sphere radius="0.004"/></geometry>
    </collision>
    <collision name="left_toe_out_sensor">
      <origin xyz="0.055 0.025 -0.026" rpy="0 0 0"/>
      <geometry><sphere radius="0.004"/></geometry>
    </collision>
    <collision name="left_toe_in_sensor">
      <origin xyz="0.055 -0.025 -0.026" rpy="0 0 0"/>
      <geometry><sphere radius="0.004"/></geometry>
    </collision>
  </link>

  <link name="right_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="7.5e-06" ixy="0" ixz="0" iyy="7.5e-06" iyz="0" izz="7.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </visual>
  </link>
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.0475" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000132813" ixy="0" ixz="0" iyy="0.000124062" iyz="0" izz="3.125e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0475" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.095"/></geometry>
    </visual>
  </link>
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.0475" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.000132813" ixy="0" ixz="0" iyy="0.000124062" iyz="0" izz="3.125e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0475" rpy="0 0 0"/>
      <geometry><box size="0.03 0.04 0.095"/></geometry>
    </visual>
  </link>
  <link name="right_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="7.5e-06" ixy="0" ixz="0" iyy="7.5e-06" iyz="0" izz="7.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </visual>
  </link>
  <link name="right_foot">
    <inertial>
      <origin xyz="0.01 0 -0.025" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="3.08333e-05" ixy="0" ixz="0" iyy="8.41667e-05" iyz="0" izz="0.000113333"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.01"/></geometry>
    </visual>
    <collision name="right_heel_sensor">
      <origin xyz="-0.035 0 -0.026" rpy="0 0 0"/>
      <geometry><sphere radius="0.004"/></geometry>
    </collision>
    <collision name="right_toe_out_sensor">
      <origin xyz="0.055 -0.025 -0.026" rpy="0 0 0"/>
      <geometry><sphere radius="0.004"/></geometry>
    </collision>
    <collision name="right_toe_in_sensor">
      <origin xyz="0.055 0.025 -0.026" rpy="0 0 0"/>
      <geometry><sphere radius="0.004"/></geometry>
    </collision>
  </link>

  <joint name="left_hip_roll" type="revolute">
    <parent link="pelvis"/>
    <child link="left_hip_roll_link"/>
    <origin xyz="0 0.04 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1.5" velocity="6.0"/>
  </joint>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="left_hip_roll_link"/>
    <child link="left_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.0" effort="1.5" velocity="6.0"/>
  </joint>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.05" upper="2.2" effort="1.5" velocity="6.0"/>
  </joint>
  <joint name="left_ankle_pitch" type="revolute">
    <parent link="left_shank"/>
    <child link="left_ankle_link"/>
    <origin xyz="0 0 -0.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="1.5" velocity="6.0"/>
  </joint>
  <joint name="left_ankle_roll" type="revolute">
    <parent link="left_ankle_link"/>
    <child link="left_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1.5" velocity="6.0"/>
  </joint>

  <joint name="right_hip_roll" type="revolute">
    <parent link="pelvis"/>
    <child link="right_hip_roll_link"/>
    <origin xyz="0 -0.04 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1.5" velocity="6.0"/>
  </joint>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="right_hip_roll_link"/>
    <child link="right_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.0" effort="1.5" velocity="6.0"/>
  </joint>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.05" upper="2.2" effort="1.5" velocity="6.0"/>
  </joint>
  <joint name="right_ankle_pitch" type="revolute">
    <parent link="right_shank"/>
    <child link="right_ankle_link"/>
    <origin xyz="0 0 -0.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="1.5" velocity="6.0"/>
  </joint>
  <joint name="right_ankle_roll" type="revolute">
    <parent link="right_ankle_link"/>
    <child link="right_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1.5" velocity="6.0"/>
  </joint>

  <dany:sensor name="left_heel" link="left_foot" xyz="-0.035 0 -0.03" radius="0.004"/>
  <dany:sensor name="left_toe_out" link="left_foot" xyz="0.055 0.025 -0.03" radius="0.004"/>
  <dany:sensor name="left_toe_in" link="left_foot" xyz="0.055 -0.025 -0.03" radius="0.004"/>
  <dany:sensor name="right_heel" link="right_foot" xyz="-0.035 0 -0.03" radius="0.004"/>
  <dany:sensor name="right_toe_out" link="right_foot" xyz="0.055 -0.025 -0.03" radius="0.004"/>
  <dany:sensor name="right_toe_in" link="right_foot" xyz="0.055 0.025 -0.03" radius="0.004"/>

  <dany:home joint="left_hip_pitch" position="-0.2"/>
  <dany:home joint="left_knee" position="0.4"/>
  <dany:home joint="left_ankle_pitch" position="-0.2"/>
  <dany:home joint="right_hip_pitch" position="-0.2"/>
  <dany:home joint="right_knee" position="0.4"/>
  <dany:home joint="right_ankle_pitch" position="-0.2"/>
</robot>
