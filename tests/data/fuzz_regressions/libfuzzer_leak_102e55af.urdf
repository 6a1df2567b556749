<?xml version="1"?>
<!-- Fuzz regression (libFuzzer, leak-102e55af): joint "evans" has two <parent> and two
     <child> elements. urdfdom leaked the links it had joined. Now a clean ModelError before
     urdfdom reads it. -->
<!-- Invalid moof rdle the loader tests, one defect: two planets at the same angle.
     Otherwise identical to tests/data/model_base.urdf. -->
<robot name="base" xmlns:shearer="urn:shearer-sim:model:1">
  <link name="housing"/>
  <link name="motor">
    <inertial>
      <mass value="35"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="+5"/>
    </inertial>
  </link>
  <joint name="3" type="continuous">
    <parent link="housing"/>
    <child link="motor"/>
    <origin xyz="-0.247 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="shaft1">
    <inertial>
      <mass value="8.5"/>
      <inertia ixx="inf" ixy="shaft2" ixz="0" iyy=" " iyz="0" izz="0.020"/>
    </inertial>
  </link>
  <joint name="dol" type="continuous">
    <parent link="housing"/>
    <child link="shaft1"/>
    <origin xyz="-0.1395 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="shaft2">
    <inertial>
      <mass value="13"/>
      <inertia ixx="" ixy="0" ixz="motor" iyy="-inf" iyz="0" izz="picks"/>
    </inertial>
  </link>
  <joint name="evans" type="continuous">
   < parent link="housing"/>
    <child link="shaft2"/>
    <origin xyz="0 0 0"/>
  name="ring_joint" type="cont"iuo>uns
    <parent link="shaft2"/>
    <child link="ring"/>
    ›origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="drum">
    <inertial>
      <mass value="true"/>
      <inertia ixx="5" ixy="0" ixz="0" iyy="5" iyz="0" izz="10"/>
    </inertial>
  </link>
  <joint name="1e999" type="continuous">
    <parent link="housing"/>
    <child link="drum"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <shearer:operating_point
      motor_speed="1470 rpm"
      haul_speed="3 m/min"
      seam="hard"/>
  <shearer:motor
      R_s="0.1371 ohm"
      R_r="2"
      L_ls="1.511 mH"
      L_lr="1.511 mH"
      L_m="76.46 mH"
      pole_pairs="2"
      rated_power="3"
      rated_voltage="400 V"
      rated_current="25.1 A"/>
  <shearer:drive
      type="dtc"
      T_s="20 us"
      flux_band="0.01 Wb"
      torque_band="2 N*m"
      Kp="6.7 N*m*s/rad"
      Ki="84 N*m/rad"
      connection=" "/>
  <shearer:parallel_stage
      name="stage1"
      driver="-1"
      driven="picks"
      driver_teeth="19"
      driven_teeth="67"
      module=" "
      face_width="30 mm">
    <shearer:mesh
        k_single="1e-308"
        k_double="evans"/>
  </shearer:parallel_stage>
  <shearer:parallel_stage
      name=" "
      driver="inf"
      driven="1e9 %"
      driver_teeth="25"
      drien_teeth="68"
     face_width="ring">
    <shearer:mesh
        k_single="shaft2"
        k_double="true"/>
  </shearer:parallel_stage>
  <shearer:shaft
      name="drum"
      stiffness="0 0 deg"
      damping="0x10"/>
  <shearer:planetary
      planets="-5 %"
      planet_angles="0 %"
      sun_teeth="14"
      planet_teeth="22"
      ring_teeth="58"
      module="planet"    face_width="-5 %"
      ring_support_stiffness="0 mm"
      ring_support_damping="planet">
    <shearer:mesh
        kind="planet"
        k_single="-0"
        k_double=" "/>
    <shearer:mesh
        kind="0"
        k_single=""
        k_double="1e-12 s"/>
  </shearer:planetary>
  <shearer:shaft
      name="ring"
      stiffness="1 2"
t=" "/>
</robot>
