# Smoke tests of motor_bench (docs/architecture.md: each scenario runs as a short ctest so
# none rots).
# Included from tests/CMakeLists.txt after shearer_add_scenario_test is defined.

# Direct-on-line start of the default motor, no load: 0.3 s covers the inrush and most of
# the run-up (about 0.47 s to 95 % speed).
shearer_add_scenario_test(motor_bench_dol_start motor_bench
  --supply dol --load none --duration 0.3 --output-rate 2000
  --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/motor_bench_dol)

# DTC from rest under a quadratic load, with extra inertia and an overridden rotor
# resistance: magnetizing, the ramp, the speed loop.
shearer_add_scenario_test(motor_bench_dtc_run motor_bench
  --supply dtc --speed-ref 300 --ramp 2000 --load quadratic --load-torque 500
  --load-speed 300 --load-inertia 2 --Rr 0.0312 --duration 0.3 --output-rate 2000
  --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/motor_bench_dtc)

# Bad motor data is refused with a message naming the value, and no run starts.
shearer_add_scenario_test(motor_bench_rejects_bad_motor_data motor_bench
  --Lm 0 --duration 0.01 --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/motor_bench_bad)
set_tests_properties(motor_bench_rejects_bad_motor_data PROPERTIES
  PASS_REGULAR_EXPRESSION "L_m must be > 0 H, got 0")
