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

# Issue 24, item 8: a stator resistance the fixed step cannot follow diverges; the guard stops
# the run with its reason (exit 3) and no non-finite row is written.
shearer_add_scenario_test(motor_bench_guard_stops_divergence motor_bench
  --Rs 1000 --duration 0.05 --output-rate 2000 --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/motor_bench_rs)
set_tests_properties(motor_bench_guard_stops_divergence PROPERTIES
  PASS_REGULAR_EXPRESSION "motor_bench: run stopped at t = [0-9.e-]+ s: guard: runaway")
# A reversal reports the torque's minimum as well as its maximum.
shearer_add_scenario_test(motor_bench_torque_min_max motor_bench
  --speed-ref -1000 --ramp 100000 --duration 0.1 --output-rate 2000
  --out ${CMAKE_CURRENT_BINARY_DIR}/smoke/motor_bench_reversal)
set_tests_properties(motor_bench_torque_min_max PROPERTIES
  PASS_REGULAR_EXPRESSION "T_e min +-[0-9]+\\.[0-9] N m at [0-9.]+ s\n  T_e max ")
