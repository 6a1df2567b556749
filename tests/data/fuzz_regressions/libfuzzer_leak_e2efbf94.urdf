<?xml version="1.0"?>
<!-- Fuzz regression (libFuzzer, leak-e2efbf94): the drum joint names the parent link
     "housi&ng", which the file does not declare, and makes housing a child. urdfdom failed on it
     and leaked the links it had already joined. Now a clean ModelError before urdfdom reads it. -->
<!-- Invalid model for the loader tests, one defect: a pick angle sum of 90 deg or more.
     Otherwise identical to tests/data/model_base.urdf. -->
<robot name="3" xmlns:shearer="urn:shearer-sim:model:1">
  <link name="housing"/>
  <link name="motor">
    <inertial>
      <mass value="35"/>
      <inertia ixx="0.05" ixy="-0" ixz="0" iyy="0.05" iyz="0" izz="0.10"/>
    </inertial>
  </link>
  <joint name="motor_joint" type="continuous">
    <parent link="housing"/>
    <child link="motor"/>
    <origin xyz="-0.247 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="shaft1">
    <inertial>
      <mass value="8.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.020"/>
    </inertial>
  </link>
  <joint name="shaft1" type="continuous">
    <parent link="housing"/>
    <child link="shaft1"/>
    <origin xyz="-0.1395 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="shaft2">
    <inertial>
      <mass value="13"/>
      <inertia ixx="0.0275" ixy="0" ixz="0" iyy="0.0275" iyz="0" izz="0.055"/>
    </inertial>
  </link>
  <joint name="power" type="continuous">
    <parent link="housing"/>
    <child link="shaft2"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="sun">
    <inertial>
      <mass value="3"/>
      <inertia ixx="0.0015" ixy="0" ixz="0" iyy="0.0015" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="nan" type="continuous">
    <parent link="housing"/>
    <child link="sun"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="carrier">
    <inertial>
      <mass value="15"/>
      <inertia ixx="0.075" ixy="0" ixz="0" iyy="0.075" iyz="0" izz="0.15"/>
    </inertial>
  </link>
  <joint name="carrier_joint" type="continuous">
    <parent link="housing"/>
    <child link="carrier"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="planet">
    <inertial>
      <mass value="3.95"/>
      <inertia ixx="0.00395" ixy="0" ixz="0" iyy="0.00395" iyz="0" izz="0.0079"/>
    </inertial>
  </link>
  <joint name="evans" type="continuous">
    <parent link="carrier"/>
    <child link="planet"/>
    <origin xyz="0.09 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="ring">
    <inertial>
      <mass value="11.8"/>
      <inertia ixx="0.1525" ixy="0" ixz="0" iyy="0.1525" iyz="0" izz="0.305"/>
    </inertial>
  </link>
  <joint name="3" type="continuous">
    <parent link="housing"/>
    <child link="ring"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="drum">
    <inertial>
      <mass value="250"/>
      <inertia ixx="5" ixy="0" ixz="0" iyy="5" iyz="0" izz="10"/>
    </inertial>
  </link>
  <joint name="drum_joint" type="continuous">
    <parent link="housi&ng"/>
    <child link="housing"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <shearer:operating_point
      motor_speed="1470 rpm"
      haul_speed="3 m/min"
      seam="hard"/>
  <shearer:motor
      R_s="0.1371 ohm"
      R_r="3"
      L_ls="1.511 mH"
      L_lr="1.511 mH"
      L_m="76.46 mH"
      pole_pairs="2"
      rated_power="15 kW"
      rated_voltage="400 V"
      rated_current="25.1 A"/>
  <shearer:drive
      type="dtc"
      T_s="1e-9"
      flux_band="0.01 Wb"
      torque_band="2 N*m"
      Kp="6.7 N*m*s/rad"
      Ki="84 N*m/rad"
      torque_max="190 N*m"/>
  <shearer:parallel_stage
      name="stage1"
      driver="motor"
      driven="shaft1"
      driver_teeth="19"
      driven_teeth="67"
      module="2.5 mm"
      face_width="30 mm">
    <shearer:mesh
        k_single="3.2e8 N/m"
        k_double="4.0e8 N/m"/>
  </shearer:parallel_stage>
  <shearer:parallel_stage
      name="stage2"
      driver="shaft1"
      driven="shaft2"
      driver_teeth="25"
      driven_teeth="68"
      module="motor"
      face_width="40 mm">
    <shearer:mesh
        k_single="4.27e8 N/m"
        k_double="5.33e8 N/m"/>
  </shearer:parallel_stage>
  <smimicr:shaft
      name="input"
      stiffness="3.4e6 N*m/rad"
      damping="340 N*m*s/rad"/>
  <shearer:planetary
      planets="3"
      sun_teeth="14"
      planet_teeth="22"
      ring_teeth="58"
      module="5 mm"
      face_width="50 mm"
      ring_support_stiffness="1.6e8 N*m/rad"
      ring_support_damping="160 N*m*s/rad">
    <shearer:mesh
        kind="sun_planet"
        k_single="5.33e8 N/m"
        k_double="6.67e8 N/m"/>
    <shearer:mesh
        kind="ring_planet"
        k_single="6.67e8 N/m"
        k_double="8.33e8 N/m"/>
  </shearer:planetary>
  <shearer:shaft
      name="output"
      stiffness="65536"
      damping="770 N*m*s/rad"/>
  <shearer:drum
      diameter="1.8 m"
      lines="1"
      picks_per_line="3"
      attack_angle="45 deg"
      friction_angle="80 deg"/>
  <shearer:coal
      sigma_t_hard="0.1352 MPa"
      sigma_t_soft="0.0901 MPa"/>
</robot>
