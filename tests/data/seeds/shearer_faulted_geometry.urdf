<?xml version="1.0"?>
<!--
  Seed of the model tests and the fuzz corpus: the default model (models/shearer.urdf) with
  the mesh stiffness of the tooth geometry and a fault of each type on each gear. The
  default model's own notes follow.

  Parameter set and provenance: docs/parameters.md, "models/shearer.urdf" (each value
  below repeats its provenance). Physics: docs/theory.md. Tag reference: models/README.md.

  Train (docs/theory.md section 1): DTC inverter -> induction motor (parallel stages lumped on the
  motor axis) -> input shaft i_mp, k_mp, c_mp -> sun -> 4 planets on the carrier <-> ring (held by a
  torsional support) -> carrier -> output shaft k_cd, c_cd -> drum <- cutting load.

  Operating point: motor 1350 r/min, drum 30.0 r/min (total ratio 45), haul 3 m/min, hard
  coal; the Goktan load there is about 94.1 kN m at the drum, 2092 N m at the motor: about
  108 % of rated torque ("the drum load exceeds the allowable value").

  URDF conventions (models/README.md): every body turns about +z on a continuous joint whose
  parent is the housing, except the ONE planet link (a template, child of the carrier);
  <inertia izz> is the polar inertia J about the axis, <mass> the mass. Joint origins place
  the axes (used for display and checked against the gear geometry). ixx and iyy are not
  used by the simulator; they are set to izz / 2 (thin disc).
-->
<robot name="shearer_cutting_unit" xmlns:shearer="urn:shearer-sim:model:1">

  <link name="housing"/>

  <!-- Motor rotor plus the lumped parallel-axis stages. J_m = 8.0 kg m^2 (docs/parameters.md:
       rotor about 5.8 plus stages). Mass 450 kg: representative for a 300 kW rotor with its
       stage gears (informative; only J enters the dynamics of a body on a fixed axis). The
       motor axis is placed 1.6 m along the ranging arm, for display only. -->
  <link name="motor">
    <inertial>
      <mass value="450"/>
      <inertia ixx="4.0" ixy="0" ixz="0" iyy="4.0" iyz="0" izz="8.0"/>
    </inertial>
  </link>
  <joint name="motor_joint" type="continuous">
    <parent link="housing"/>
    <child link="motor"/>
    <origin xyz="-1.6 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Sun with its floating shaft: J_s = 0.06 kg m^2, 10 kg (docs/parameters.md). -->
  <link name="sun">
    <inertial>
      <mass value="10"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.06"/>
    </inertial>
  </link>
  <joint name="sun_joint" type="continuous">
    <parent link="housing"/>
    <child link="sun"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Carrier: J_c = 6.0 kg m^2 (docs/parameters.md); the planets' mass enters through the planet
       bodies (carrier row of the mass matrix J_c + N m_p r_c^2 + N J_p = 9.987 kg m^2).
       Mass 180 kg: representative (about 2 J_c / r^2 for a 0.26 m carrier), informative. -->
  <link name="carrier">
    <inertial>
      <mass value="180"/>
      <inertia ixx="3.0" ixy="0" ixz="0" iyy="3.0" iyz="0" izz="6.0"/>
    </inertial>
  </link>
  <joint name="carrier_joint" type="continuous">
    <parent link="housing"/>
    <child link="carrier"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- The planet template: ONE planet's inertia, J_p = 0.15 kg m^2, 30 kg (docs/parameters.md:
       solid disc 200 mm x 150 mm, bored). shearer:planetary sets how many planets there are
       and where; this joint origin is planet 1 at r_c = m (z_s + z_p) / 2 = 168 mm. -->
  <link name="planet">
    <inertial>
      <mass value="30"/>
      <inertia ixx="0.075" ixy="0" ixz="0" iyy="0.075" iyz="0" izz="0.15"/>
    </inertial>
  </link>
  <joint name="planet_joint" type="continuous">
    <parent link="carrier"/>
    <child link="planet"/>
    <origin xyz="0.168 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Ring: J_r = 12.0 kg m^2 (docs/parameters.md). Mass 140 kg: representative (thin ring of
       radius about 0.29 m), informative. -->
  <link name="ring">
    <inertial>
      <mass value="140"/>
      <inertia ixx="6.0" ixy="0" ixz="0" iyy="6.0" iyz="0" izz="12.0"/>
    </inertial>
  </link>
  <joint name="ring_joint" type="continuous">
    <parent link="housing"/>
    <child link="ring"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Drum: J_d = 1500 kg m^2 (docs/parameters.md: 1.8 m drum, a few tonnes). Mass 3500 kg:
       representative for that inertia (J / r_g^2 with r_g about 0.65 m), informative. -->
  <link name="drum">
    <inertial>
      <mass value="3500"/>
      <inertia ixx="750" ixy="0" ixz="0" iyy="750" iyz="0" izz="1500"/>
    </inertial>
  </link>
  <joint name="drum_joint" type="continuous">
    <parent link="housing"/>
    <child link="drum"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Operating point (docs/parameters.md): motor 1350 r/min, haul 3 m/min, hard coal. -->
  <shearer:operating_point
      motor_speed="1350 rpm"
      haul_speed="3 m/min"
      seam="hard"/>

  <!-- Motor: 300 kW, 1140 V line-line, star, 50 Hz, p = 2 (common shearer cutting-motor
       class, 1140 V, 200-500 kW). R_s, R_r, L_ls = L_lr, L_m: the 200 hp / 400 V / 50 Hz
       preset of the MATLAB machine library (R_s 0.01379 ohm, R_r 0.007728 ohm,
       L_ls = L_lr 0.152 mH, L_m 7.69 mH) scaled at constant per-unit impedance by
       (1140^2 / 300 kW) / (400^2 / 149.1 kW) = 4.04. Rated current about 176 A RMS
       (equivalent-circuit check: about 1488 r/min at 1938 N m). -->
  <shearer:motor
      link="motor"
      R_s="0.0557 ohm"
      R_r="0.0312 ohm"
      L_ls="0.614 mH"
      L_lr="0.614 mH"
      L_m="31.06 mH"
      pole_pairs="2"
      rated_power="300 kW"
      rated_voltage="1140 V"
      rated_frequency="50 Hz"
      rated_current="176 A"/>

  <!-- DTC drive (docs/parameters.md, docs/theory.md section 6):
       V_dc 1600 V (a diode bridge on 1140 V gives about 1539 V);
       T_s 20 us and speed loop 100 us (the Simulink DTC drive's usual sampling);
       flux band +-0.03 Wb (about 1 % of rated flux), torque band +-40 N m (about 2 % of
       rated torque);
       psi_ref 2.9 Wb (rated stator flux V_ph,peak / w_s = 2.96 Wb), base speed 1500 r/min;
       speed PI Kp 540 N m s/rad, Ki 6800 N m/rad (about 10 Hz speed bandwidth on
       8.6 kg m^2), T_max 3900 N m (2x rated torque);
       ramp_max 1000 r/min/s (docs/theory.md section 6 default; a scenario's own ramps are slower).
       The ideal and direct-on-line values are used only when type is changed; they are
       written out so that a change of type needs no other edit. -->
  <shearer:drive
      type="dtc"
      V_dc="1600 V"
      T_s="20 us"
      speed_period="100 us"
      flux_band="0.03 Wb"
      torque_band="40 N*m"
      flux_ref="2.9 Wb"
      base_speed="1500 rpm"
      Kp="540 N*m*s/rad"
      Ki="6800 N*m/rad"
      torque_max="3900 N*m"
      ramp_max="1000 rpm/s"
      flux_source="estimator"
      ideal_Kp="2000 N*m*s/rad"
      ideal_Ki="1e5 N*m/rad"
      dol_voltage="1140 V"
      dol_frequency="50 Hz"
      connection="star"
      switch_on="0 s"/>

  <!-- Input shaft, motor to sun (docs/theory.md section 2): i_mp 9.107 (total ratio
       i_mp (1 + 67 / 17) = 45 = 1350 / 30), k_mp 3.0e5 N m/rad and c_mp 30 N m s/rad
       referred to the motor side (docs/parameters.md). -->
  <shearer:shaft
      name="input"
      from="motor"
      to="sun"
      ratio="9.107"
      stiffness="3.0e5 N*m/rad"
      damping="30 N*m*s/rad"/>

  <!-- Planetary (docs/parameters.md): 4-planet NGW stage as in shearer rocker arms,
       z_s / z_p / z_r = 17 / 25 / 67 ((17 + 67) / 4 = 21, ratio 1 + 67 / 17 = 4.941);
       module 8 mm, pressure angle 20 deg, face width 150 mm: contact ratios 1.56
       (sun-planet) and 1.95 (ring-planet). Planets equally spaced (0, 90, 180, 270 deg),
       sun/ring phase 0 (docs/theory.md section 3.2 default). Ring bolted to the housing:
       k_r 1.0e9 N m/rad, c_r 1.0e3 N m s/rad. -->
  <shearer:planetary
      planets="4"
      sun_teeth="17"
      planet_teeth="25"
      ring_teeth="67"
      module="8 mm"
      pressure_angle="20 deg"
      face_width="150 mm"
      addendum="1"
      ring_phase="0"
      sun="sun"
      planet="planet"
      carrier="carrier"
      ring="ring"
      ring_support_stiffness="1.0e9 N*m/rad"
      ring_support_damping="1.0e3 N*m*s/rad">
    <!-- Sun-planet meshes: k_single 1.6e9 N/m, k_double 2.0e9 N/m (ISO 6336-style
         single-pair stiffness for a 150 mm face; double/single = 1.25). Damping ratio 0.07,
         profile error 3 um, no backlash (docs/parameters.md). -->
    <shearer:mesh
        kind="sun_planet"
        k_single="1.6e9 N/m"
        k_double="2.0e9 N/m"
        damping_ratio="0.07"
        profile_error="3 um"
        profile_error_phase="0 deg"
        backlash="0 mm"
        shape="geometry"/>
    <!-- Ring-planet meshes: internal meshes are stiffer, 2.0e9 / 2.5e9 N/m
         (docs/parameters.md). -->
    <shearer:mesh
        kind="ring_planet"
        k_single="2.0e9 N/m"
        k_double="2.5e9 N/m"
        damping_ratio="0.07"
        profile_error="3 um"
        profile_error_phase="0 deg"
        backlash="0 mm"
        shape="geometry"/>
    <shearer:fault gear="planet" planet="1" tooth="0" type="root_crack" crack_depth="30 %"
        crack_angle="40 deg" crack_width_fraction="0.8" crack_profile="linear"/>
    <shearer:fault gear="sun" tooth="16" type="spall" spall_width="20 mm" spall_length="4 mm"
        spall_position="0.25"/>
    <shearer:fault gear="ring" tooth="66" type="missing"/>
  </shearer:planetary>

  <!-- Output shaft, carrier to drum: spline and drum hub, k_cd 5.0e7 N m/rad,
       c_cd 5.0e3 N m s/rad (docs/parameters.md). -->
  <shearer:shaft
      name="output"
      from="carrier"
      to="drum"
      ratio="1"
      stiffness="5.0e7 N*m/rad"
      damping="5.0e3 N*m*s/rad"/>

  <!-- Drum and Goktan load (docs/parameters.md, docs/theory.md section 4): pick-tip diameter 1.8 m,
       12 transversal lines (the paper's drum has 12) of 3 picks, attack angle 45 deg and
       friction angle 10 deg (typical conical picks). Front drum (phi_u = pi). Seam height
       2.5 m: representative for a 1.8 m drum (used only if position is changed to rear;
       it must lie between D and 2 D). Delayed chip depth (the default: the quasi-static
       form destabilises the drum mode). No random fluctuation (the paper simulates the mean
       load); bandwidth 50 Hz if it is switched on. At the operating point: h_m 21.22 mm,
       M_d 94.1 kN m. -->
  <shearer:drum
      link="drum"
      diameter="1.8 m"
      lines="12"
      picks_per_line="3"
      attack_angle="45 deg"
      friction_angle="10 deg"
      position="front"
      seam_height="2.5 m"
      chip_depth="delayed"
      fluctuation="0"
      fluctuation_bandwidth="50 Hz"/>

  <!-- Coal tensile strengths, hard 3.0 MPa and soft 2.0 MPa (docs/parameters.md: coal tensile
       strength is about a tenth of its compressive strength). -->
  <shearer:coal
      sigma_t_hard="3.0 MPa"
      sigma_t_soft="2.0 MPa"/>

</robot>
