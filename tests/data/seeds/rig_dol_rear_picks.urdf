<?xml version="1.0"?>
<!-- Seed of the model tests and the fuzz corpus: the test rig (models/test_rig.urdf) on the
     grid (drive type dol), with a rear drum and the pick-by-pick load. -->
<!--
  The paper's scaled-down test rig (docs/parameters.md, "models/test_rig.urdf"): DTC converter and
  motor, a two-stage parallel-axis reducer (here two EXPLICIT spur stages), a planetary
  reducer, and a dynamometer as the "drum" load, with transducers at the parallel-reducer
  input, the planetary input and the drum.

  Known from the paper: planetary 14 / 22 / 58, 3 planets (ratio 5.143), module 5 mm; drum
  29.8 r/min at 3 m/min haul; drum load 4300 N m there; motor 15 kW, 400 V, 50 Hz, p = 2.
  Everything else is chosen here, each value with its reason in a comment.

  Scaling rules used for the values the paper does not give:
  - motor electrical data: the 200 hp / 400 V / 50 Hz preset of the MATLAB machine library
    (R_s 0.01379 ohm, R_r 0.007728 ohm, L_ls = L_lr 0.152 mH, L_m 7.69 mH, rated 149.1 kW)
    scaled at constant per-unit impedance: Z_base = V^2 / P, factor
    (400^2 / 15 kW) / (400^2 / 149.1 kW) = 149.1 / 15 = 9.943;
  - inertias and masses: from the gear dimensions (steel discs, 7850 kg/m^3) or catalogue
    values, as stated at each link;
  - torsional stiffnesses and damping: full-scale value times (size ratio)^3, the size ratio
    being the ratio of the relevant gear radius (a shaft's torsional stiffness goes as
    G d^4 / l, i.e. as size^3 at similar proportions);
  - mesh stiffnesses: full-scale value per unit face width (1.6e9 N/m / 150 mm for a
    single sun-planet pair) times this rig's face width.

  Ratio: chosen so that the motor runs near 1350 r/min at the rig's 29.8 r/min drum speed,
  as the full-scale unit does (total ratio 45 there). Then scheme 1's +10 % asks about
  1485 r/min, below the 1500 r/min base speed, where the drive still has voltage headroom
  (see the drive below). Target total 1350 / 29.8 = 45.30; the planetary gives
  1 + 58 / 14 = 5.1429, so the two spur stages need 45.30 / 5.1429 = 8.809. Stage 2 keeps
  68 / 25 = 2.720; stage 1 then needs 3.238: 68 / 21 = 3.2381 (21 and 68 share no factor, a
  hunting-tooth pair; 21 teeth is above the 17 at which a 20 deg pinion undercuts).
  Parallel total 8.8076, total 45.296 (0.01 % from the target). At 29.8 r/min on the drum
  the motor turns at 1349.8 r/min. Each external stage reverses the direction; two stages
  keep the drum turning forwards. The loader's rules hold: every contact ratio is between
  1 and 2.5 (1.69 and 1.71 for the stages, 1.52 and 1.97 in the planetary) and the
  planetary assembles ((14 + 58) / 3 = 24).

  Layout (display only; the simulator takes centre distances from the teeth): shaft2 is
  coaxial with the sun, carrier, ring and drum at the origin; shaft1 sits at the stage-2
  centre distance 3 mm (25 + 68) / 2 = 139.5 mm from it, the motor at the stage-1 centre
  distance 2.5 mm (21 + 68) / 2 = 111.25 mm from shaft1.
-->
<robot name="shearer_test_rig" xmlns:shearer="urn:shearer-sim:model:1">

  <link name="housing"/>

  <!-- Motor rotor with the stage-1 pinion: J 0.10 kg m^2 (catalogue rotor inertia of a
       15 kW 4-pole induction motor, 160 frame: 0.08-0.12 kg m^2; the 21-tooth pinion adds
       about 0.0003), rotor mass 35 kg (informative). -->
  <link name="motor">
    <inertial>
      <mass value="35"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.10"/>
    </inertial>
  </link>
  <joint name="motor_joint" type="continuous">
    <parent link="housing"/>
    <child link="motor"/>
    <origin xyz="-0.25075 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Intermediate shaft: stage-1 wheel (68 teeth, module 2.5 mm, r = 85 mm, 30 mm face, a
       solid steel disc: 5.35 kg, 0.0193 kg m^2) plus the stage-2 pinion (25 teeth, module
       3 mm, 40 mm face: 1.4 kg, 0.001 kg m^2) and the shaft: J 0.021 kg m^2, 8.7 kg. -->
  <link name="shaft1">
    <inertial>
      <mass value="8.7"/>
      <inertia ixx="0.0105" ixy="0" ixz="0" iyy="0.0105" iyz="0" izz="0.021"/>
    </inertial>
  </link>
  <joint name="shaft1_joint" type="continuous">
    <parent link="housing"/>
    <child link="shaft1"/>
    <origin xyz="-0.1395 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Output shaft of the parallel reducer: stage-2 wheel (68 teeth, module 3 mm,
       r = 102 mm, 40 mm face: 10.3 kg, 0.053 kg m^2) and the shaft: J 0.055 kg m^2, 13 kg.
       Coaxial with the sun, which it drives through the input shaft. -->
  <link name="shaft2">
    <inertial>
      <mass value="13"/>
      <inertia ixx="0.0275" ixy="0" ixz="0" iyy="0.0275" iyz="0" izz="0.055"/>
    </inertial>
  </link>
  <joint name="shaft2_joint" type="continuous">
    <parent link="housing"/>
    <child link="shaft2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Sun: 14 teeth, module 5 mm (r = 35 mm, tip 40 mm), 50 mm face, with its shaft:
       3 kg, J 0.003 kg m^2. -->
  <link name="sun">
    <inertial>
      <mass value="3"/>
      <inertia ixx="0.0015" ixy="0" ixz="0" iyy="0.0015" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="sun_joint" type="continuous">
    <parent link="housing"/>
    <child link="sun"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Carrier: J_c 0.15 kg m^2, 15 kg (plate carrier for r_c = 90 mm; representative). -->
  <link name="carrier">
    <inertial>
      <mass value="15"/>
      <inertia ixx="0.075" ixy="0" ixz="0" iyy="0.075" iyz="0" izz="0.15"/>
    </inertial>
  </link>
  <joint name="carrier_joint" type="continuous">
    <parent link="housing"/>
    <child link="carrier"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Planet template: 22 teeth, module 5 mm (tip radius 60 mm), 50 mm face, 20 mm bore
       radius: 3.95 kg, J = m (r_o^2 + r_i^2) / 2 = 0.0079 kg m^2. Planet 1 at
       r_c = 5 mm (14 + 22) / 2 = 90 mm. -->
  <link name="planet">
    <inertial>
      <mass value="3.95"/>
      <inertia ixx="0.00395" ixy="0" ixz="0" iyy="0.00395" iyz="0" izz="0.0079"/>
    </inertial>
  </link>
  <joint name="planet_joint" type="continuous">
    <parent link="carrier"/>
    <child link="planet"/>
    <origin xyz="0.09 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Ring: 58 teeth, module 5 mm (r = 145 mm), 175 mm outer radius, 50 mm face:
       11.8 kg, J = m (r_o^2 + r_i^2) / 2 = 0.305 kg m^2. -->
  <link name="ring">
    <inertial>
      <mass value="11.8"/>
      <inertia ixx="0.1525" ixy="0" ixz="0" iyy="0.1525" iyz="0" izz="0.305"/>
    </inertial>
  </link>
  <joint name="ring_joint" type="continuous">
    <parent link="housing"/>
    <child link="ring"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- "Drum": the dynamometer rotor with its coupling. J 10 kg m^2: the full-scale drum's
       1500 kg m^2 scaled as torque^(5/3) for similar machines ((4300 / 94100)^(5/3) = 0.0058,
       giving 8.7), rounded up for the coupling; 250 kg (informative). -->
  <link name="drum">
    <inertial>
      <mass value="250"/>
      <inertia ixx="5" ixy="0" ixz="0" iyy="5" iyz="0" izz="10"/>
    </inertial>
  </link>
  <joint name="drum_joint" type="continuous">
    <parent link="housing"/>
    <child link="drum"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <!-- Operating point: motor 1349.83 r/min, so the drum turns at 29.800 r/min through the
       total ratio 45.296; haul 3 m/min, hard coal. -->
  <shearer:operating_point
      motor_speed="1349.83 rpm"
      haul_speed="3 m/min"
      seam="hard"/>

  <!-- Motor: 15 kW, 400 V line-line, 50 Hz, p = 2 (docs/parameters.md), the 200 hp preset scaled
       by 9.943 (see the header): R_s 0.01379 x 9.943 = 0.1371 ohm, R_r 0.007728 x 9.943
       = 0.07684 ohm, L_ls = L_lr 0.152 mH x 9.943 = 1.511 mH, L_m 7.69 mH x 9.943
       = 76.46 mH. Rated current: the full-scale 176 A at constant per-unit current,
       176 A x (15 / 300) x (1140 / 400) = 25.1 A. At constant per-unit impedance the
       rated slip, hence the rated speed (about 1488 r/min), is that of the preset. -->
  <shearer:motor
      link="motor"
      R_s="0.1371 ohm"
      R_r="0.07684 ohm"
      L_ls="1.511 mH"
      L_lr="1.511 mH"
      L_m="76.46 mH"
      pole_pairs="2"
      rated_power="15 kW"
      rated_voltage="400 V"
      rated_frequency="50 Hz"
      rated_current="25.1 A"/>

  <!-- DTC drive, chosen by the full-scale rules (docs/parameters.md):
       V_dc 600 V. A six-pulse diode bridge on 400 V gives 3 sqrt(2) / pi x 400 = 540 V, which
       leaves no headroom for scheme 1: at 1485 r/min the stator frequency is about 50.6 Hz
       and the flux 1.02 Wb needs w_s psi_ref = 324 V of voltage vector, while the hexagon's
       inscribed circle is V_dc / sqrt(3) = 312 V at 540 V; the motor then cannot follow
       its reference. 600 V (346 V) gives 7 % headroom at 1485 r/min (the full-scale drive
       has 1.4 %: 1600 V / sqrt(3) = 924 V against 2.9 Wb x 2 pi 50 Hz = 911 V), as from an
       active front end or a boosted DC link;
       T_s 20 us, speed loop 100 us: as full scale;
       flux_ref 1.02 Wb: 98 % of the rated stator flux sqrt(2/3) 400 V / (2 pi 50 Hz)
       = 1.040 Wb, as 2.9 / 2.96 at full scale; base speed 1500 r/min;
       flux band +-0.01 Wb (about 1 % of rated flux), torque band +-2 N m (about 2 % of the
       rated torque 15 kW / 1488 r/min = 96.3 N m); T_max 190 N m (about 2x rated);
       speed PI for about 10 Hz bandwidth on the inertia on the motor axis,
       J = 0.100 + 0.021 / 3.238^2 + (0.055 + 0.003) / 8.808^2
           + (0.15 + 3 x 3.95 x 0.09^2 + 3 x 0.0079 + 10) / 45.30^2 = 0.1078 kg m^2:
       Kp = J 2 pi 10 Hz = 6.8 N m s/rad; Ki = Kp x 12.6 rad/s = 85 N m/rad (the full-scale
       Ki / Kp = 6800 / 540). ramp_max 1000 r/min/s (docs/theory.md section 6 default).
       The load at the operating point is 4300 / 45.296 = 94.9 N m on the motor, 99 % of
       the rated torque. -->
  <shearer:drive
      type="dol"
      V_dc="600 V"
      T_s="20 us"
      speed_period="100 us"
      flux_band="0.01 Wb"
      torque_band="2 N*m"
      flux_ref="1.02 Wb"
      base_speed="1500 rpm"
      Kp="6.8 N*m*s/rad"
      Ki="85 N*m/rad"
      torque_max="190 N*m"
      ramp_max="1000 rpm/s"
      flux_source="estimator"
      ideal_Kp="2000 N*m*s/rad"
      ideal_Ki="1e5 N*m/rad"
      dol_voltage="400 V"
      dol_frequency="50 Hz"
      connection="star"
      switch_on="0 s"/>

  <!-- Stage 1, motor -> shaft1: 21 / 68 teeth (hunting tooth: no common factor), module
       2.5 mm (motor torque about 95 N m: tooth force about 3.9 kN on a 30 mm face), 20 deg,
       contact ratio 1.69. Mesh stiffness by face width: 1.6e9 N/m x 30 / 150 = 3.2e8 N/m
       single, x 1.25 = 4.0e8 N/m double; damping ratio, profile error and backlash as the
       full-scale meshes. -->
  <shearer:parallel_stage
      name="stage1"
      driver="motor"
      driven="shaft1"
      driver_teeth="21"
      driven_teeth="68"
      module="2.5 mm"
      pressure_angle="20 deg"
      face_width="30 mm"
      addendum="1"
      phase="0">
    <shearer:mesh
        kind="external"
        k_single="3.2e8 N/m"
        k_double="4.0e8 N/m"
        damping_ratio="0.07"
        profile_error="3 um"
        profile_error_phase="0 deg"
        backlash="0 mm"/>
  </shearer:parallel_stage>

  <!-- Stage 2, shaft1 -> shaft2: 25 / 68 teeth (hunting tooth), module 3 mm (about
       310 N m: tooth force about 8 kN on a 40 mm face), 20 deg, contact ratio 1.71. Mesh
       stiffness 1.6e9 N/m x 40 / 150 = 4.27e8 N/m single, 5.33e8 N/m double. -->
  <shearer:parallel_stage
      name="stage2"
      driver="shaft1"
      driven="shaft2"
      driver_teeth="25"
      driven_teeth="68"
      module="3 mm"
      pressure_angle="20 deg"
      face_width="40 mm"
      addendum="1"
      phase="0">
    <shearer:mesh
        kind="external"
        k_single="4.27e8 N/m"
        k_double="5.33e8 N/m"
        damping_ratio="0.07"
        profile_error="3 um"
        profile_error_phase="0 deg"
        backlash="0 mm"/>
  </shearer:parallel_stage>

  <!-- Input shaft, shaft2 -> sun, ratio 1 (the stages are explicit). Full-scale sun shaft on
       the sun side: k_mp i_mp^2 = 3.0e5 x 9.107^2 = 2.49e7 N m/rad, c_mp i_mp^2 = 2490
       N m s/rad; scaled by (35 / 68)^3 = 0.136 (sun pitch radii): 3.4e6 N m/rad, 340 N m s/rad.
       (The rig's transducer at the planetary input sits on this shaft.) -->
  <shearer:shaft
      name="input"
      from="shaft2"
      to="sun"
      ratio="1"
      stiffness="3.4e6 N*m/rad"
      damping="340 N*m*s/rad"/>

  <!-- Planetary (docs/parameters.md): 14 / 22 / 58, 3 planets ((14 + 58) / 3 = 24), module 5 mm,
       20 deg; face width 50 mm (chosen: b / m = 10); contact ratios 1.52 (sun-planet) and
       1.97 (ring-planet). Ring support scaled from 1.0e9 N m/rad and 1.0e3 N m s/rad by
       (145 / 268)^3 = 0.158 (ring pitch radii): 1.6e8 N m/rad, 160 N m s/rad. -->
  <shearer:planetary
      planets="3"
      sun_teeth="14"
      planet_teeth="22"
      ring_teeth="58"
      module="5 mm"
      pressure_angle="20 deg"
      face_width="50 mm"
      addendum="1"
      ring_phase="0"
      sun="sun"
      planet="planet"
      carrier="carrier"
      ring="ring"
      ring_support_stiffness="1.6e8 N*m/rad"
      ring_support_damping="160 N*m*s/rad">
    <!-- Full-scale mesh stiffnesses times 50 / 150 (face width): sun-planet
         1.6e9 / 2.0e9 -> 5.33e8 / 6.67e8 N/m; ring-planet 2.0e9 / 2.5e9 -> 6.67e8 / 8.33e8 N/m.
         Damping ratio 0.07, profile error 3 um, no backlash, as full scale. -->
    <shearer:mesh
        kind="sun_planet"
        k_single="5.33e8 N/m"
        k_double="6.67e8 N/m"
        damping_ratio="0.07"
        profile_error="3 um"
        profile_error_phase="0 deg"
        backlash="0 mm"/>
    <shearer:mesh
        kind="ring_planet"
        k_single="6.67e8 N/m"
        k_double="8.33e8 N/m"
        damping_ratio="0.07"
        profile_error="3 um"
        profile_error_phase="0 deg"
        backlash="0 mm"/>
  </shearer:planetary>

  <!-- Output shaft, carrier -> dynamometer (with the drum transducer): full-scale 5.0e7 N m/rad
       and 5.0e3 N m s/rad scaled by (90 / 168)^3 = 0.154 (carrier radii): 7.7e6 N m/rad,
       770 N m s/rad. -->
  <shearer:shaft
      name="output"
      from="carrier"
      to="drum"
      ratio="1"
      stiffness="7.7e6 N*m/rad"
      damping="770 N*m*s/rad"/>

  <!-- Load law: the dynamometer emulates the full-scale drum's Goktan law (same geometry:
       1.8 m, 12 lines of 3 picks, 45 deg attack, 10 deg friction, front drum, delayed chip
       depth), with sigma_t calibrated to the rig's 4300 N m. Calibration (docs/theory.md
       section 4); it depends only on the drum speed and the haul speed, not on the ratio:
       w_d = 29.8 r/min = 3.1206 rad/s, v_q = 3 m/min = 0.05 m/s, front drum phi_u = pi:
       h_m = (2 / pi) 2 pi v_q / (w_d m_l) = 4 x 0.05 / (3.1206 x 3) = 21.363 mm;
       x = 0.5 (90 - 45) + 10 = 32.5 deg, sin^2 x / cos x = 0.34230;
       M_d = N_l (D / 2) (0.5 m_l) Z = 16.2 m x Z, so Z = 4300 / 16.2 = 265.4 N per pick;
       sigma_t = Z / (4 pi h_m^2 x 0.34230) = 265.4 / 1.963e-3 m^2 = 0.13521 MPa.
       With sigma_t = 0.1352 MPa the load at the operating point is 4299.6 N m.
       Seam height 2.5 m as full scale (used only for a rear drum). -->
  <shearer:drum
      link="drum"
      load="picks"
      pick_strength_variation="0.1"
      diameter="1.8 m"
      lines="12"
      picks_per_line="3"
      attack_angle="45 deg"
      friction_angle="10 deg"
      position="rear"
      seam_height="2.5 m"
      chip_depth="delayed"
      fluctuation="0"
      fluctuation_bandwidth="50 Hz"/>

  <!-- Hard seam: the calibrated 0.1352 MPa; soft seam: the full-scale soft/hard ratio
       2.0 / 3.0, 0.0901 MPa. -->
  <shearer:coal
      sigma_t_hard="0.1352 MPa"
      sigma_t_soft="0.0901 MPa"/>

</robot>
