# Every scenario executable runs as a short smoke test so none rots.
set(_out ${CMAKE_CURRENT_BINARY_DIR}/smoke)
shearer_add_scenario_test(smoke_steady_cut steady_cut --duration 0.05 --output-rate 2000 --no-progress --out ${_out}/steady_cut)
shearer_add_scenario_test(smoke_steady_cut_rig steady_cut --model ${PROJECT_SOURCE_DIR}/models/test_rig.urdf --duration 0.05 --output-rate 2000 --no-progress --out ${_out}/steady_cut_rig)
shearer_add_scenario_test(smoke_scheme1 scheme1 --duration 1.2 --t-change 1.0 --ramp-time 0.1 --output-rate 2000 --no-progress --no-figures --out ${_out}/scheme1)
shearer_add_scenario_test(smoke_scheme2_rig scheme2 --model ${PROJECT_SOURCE_DIR}/models/test_rig.urdf --duration 1.4 --t-change 1.0 --ramp-time 0.1 --output-rate 2000 --no-progress --no-figures --out ${_out}/scheme2_rig)
shearer_add_scenario_test(smoke_compare compare --duration 1.2 --t-change 1.0 --ramp-time 0.05 --output-rate 2000 --no-progress --out ${_out}/compare)
shearer_add_scenario_test(smoke_closed_loop closed_loop --duration 1.2 --output-rate 2000 --no-progress --no-figures --out ${_out}/closed_loop)
shearer_add_scenario_test(smoke_coordinated coordinated --duration 1.2 --output-rate 2000 --no-progress --no-figures --out ${_out}/coordinated)
include(${CMAKE_CURRENT_SOURCE_DIR}/motor_bench_tests.cmake)
shearer_add_scenario_test(smoke_modal modal --no-figures --out ${_out}/modal)
shearer_add_scenario_test(smoke_modal_rig modal --model ${PROJECT_SOURCE_DIR}/models/test_rig.urdf --out ${_out}/modal_rig)
shearer_add_scenario_test(smoke_mesh_stiffness mesh_stiffness --model ${PROJECT_SOURCE_DIR}/models/test_rig.urdf --samples 100 --no-figures --out ${_out}/mesh_stiffness)
shearer_add_scenario_test(smoke_fault_study fault_study --duration 1.3 --t-change 0.6 --ramp-time 0.05 --output-rate 2000 --no-progress --no-figures --out ${_out}/fault_study)
shearer_add_scenario_test(smoke_calibrate calibrate --model ${PROJECT_SOURCE_DIR}/models/test_rig.urdf --data ${PROJECT_SOURCE_DIR}/models/data/rig_3m_min.csv --law power --fit sigma_t_hard,power_exponent --no-figures --out ${_out}/calibrate)

# Issue 24. Every flag an executable's --help lists changes its results or is documented as
# leaving them alone (tests/contract/flag_contract.py; the runs go two at a time).
add_test(NAME flag_contract
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/contract/flag_contract.py
    ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/flag_contract)
set_tests_properties(flag_contract PROPERTIES TIMEOUT 900 LABELS contract)
# A grid value the scenario refuses stops the sweep before any run, naming flag and value.
shearer_add_scenario_test(sweep_refuses_bad_grid_value sweep --scenario steady_cut
  --grid haul-speed=2,0 --out ${_out}/sweep_bad_grid -- --duration 0.01)
set_tests_properties(sweep_refuses_bad_grid_value PROPERTIES
  PASS_REGULAR_EXPRESSION "nothing was run: run_0001 \\(--haul-speed 0\\): --haul-speed")
# Distinct --phase positions get distinct labels (0.9999999 is not "tau1"); a repeated one is
# refused.
shearer_add_scenario_test(modal_phase_labels modal --phase 0.2000001,0.2000004,0.9999999
  --no-figures --out ${_out}/modal_phase)
set_tests_properties(modal_phase_labels PROPERTIES
  PASS_REGULAR_EXPRESSION "tau0\\.2000001.*tau0\\.2000004.*tau0\\.9999999")
shearer_add_scenario_test(modal_phase_repeated modal --phase 0.2,0.20 --no-figures
  --out ${_out}/modal_phase_repeated)
set_tests_properties(modal_phase_repeated PROPERTIES
  PASS_REGULAR_EXPRESSION "--phase: position 0.2 is given twice")
# Hexadecimal is not a number (CLI11 would read 0x10 as 16 s).
shearer_add_scenario_test(decimal_numbers_only steady_cut --duration 0x10 --out ${_out}/hex)
set_tests_properties(decimal_numbers_only PROPERTIES
  PASS_REGULAR_EXPRESSION "--duration: '0x10' is not a number \\(decimal digits\\)")
