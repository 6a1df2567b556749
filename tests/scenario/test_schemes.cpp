// The paper's findings on the default model (docs/findings.md), through the same scheme runner
// the executables use: scheme 1, scheme 2, closed loop, coordinated.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "scheme_common.h"
#include "support/test_models.h"

using namespace shearer;
using namespace shearer::test;

namespace {

constexpr double kRpm = 2 * M_PI / 60;

/// Common options for a short, figure-less run into the test's own folder. 2 kHz output is
/// plenty for currents and loads (the 20 Hz filter) and keeps the CSV small.
CommonOptions testOptions(const std::string& name, double duration) {
  CommonOptions o;
  o.model_path = modelPath("shearer.urdf");
  o.out = (std::filesystem::temp_directory_path() / ("shearer_test_" + name)).string();
  o.duration = duration;
  o.output_rate = 2000;
  o.progress = false;
  o.figures = false;
  return o;
}

struct Run {
  nlohmann::json summary;
  SchemeMetrics m;
};

const Run& scheme1() {
  static const Run r = [] {
    Run x;
    SchemeFlags f;
    x.summary = runScheme(
        testOptions("scheme1", 6.0), f,
        [](const DriveTrain& t, double) { return makeScheme1(t.model(), 0.10, 1.0, 1.0, 6.0); },
        &x.m);
    return x;
  }();
  return r;
}

const Run& scheme2() {
  static const Run r = [] {
    Run x;
    SchemeFlags f;
    x.summary = runScheme(
        testOptions("scheme2", 6.0), f,
        [](const DriveTrain& t, double) {
          return makeScheme2(t.model(), 0.10, 2.0 / 3.0, 1.0, 1.0, 6.0);
        },
        &x.m);
    return x;
  }();
  return r;
}

/// The Goktan law at constant haul speed: M_d ~ (v_q / n)^2, so a 10 % speed rise gives
/// 1 / 1.1^2 = 0.826, a 17.4 % drop.
constexpr double kGoktanRatio = 1.0 / (1.1 * 1.1);
/// The bound: within 2 % of the prediction.
constexpr double kLoadDropRel = 0.02;

}  // namespace

// One test case runs both schemes once: ctest runs every test case in its own process, so
// the two runs are shared by all the findings checked here. They last the paper's 6 s: the
// "after" window [5, 6] s then lies past the drum mode's ringing from the change (in a 3 s
// run the window [2.5, 3] s still holds it, and the torque ripple there exceeds the one
// before the change).
TEST_CASE("Schemes 1 and 2 reproduce the paper findings on the default model", "[scenario]") {
  const Run& r1 = scheme1();
  const Run& r2 = scheme2();
  // The filtered current's steady ripple is about 0.1 A RMS, 0.3 A peak.
  constexpr double kRippleA = 0.5;

  // Scheme 1: during 1-2 s the current of acceleration adds to the load current...
  CHECK(r1.m.i_peak > r1.m.i_before + 2 * kRippleA);
  CHECK(r1.m.t_i_peak > 1.0);
  CHECK(r1.m.t_i_peak < 2.0);
  // ...and after the change it settles below the 0.5-1 s value.
  CHECK(r1.m.i_after < r1.m.i_before - 2 * kRippleA);
  CHECK(r1.m.stable.value() == false);
  // Drum load, drum shaft torque and mesh force drop as the Goktan law predicts.
  CHECK_THAT(r1.m.M_after / r1.m.M_before, Catch::Matchers::WithinRel(kGoktanRatio, kLoadDropRel));
  CHECK_THAT(r1.m.Tcd_after / r1.m.Tcd_before,
             Catch::Matchers::WithinRel(kGoktanRatio, kLoadDropRel));
  CHECK_THAT(r1.m.F_after / r1.m.F_before, Catch::Matchers::WithinRel(kGoktanRatio, kLoadDropRel));

  // Scheme 2: never above the 0.5-1 s value during 1-4 s, and lower at the end.
  CHECK(r2.m.i_peak <= r2.m.i_before + kRippleA);
  CHECK(r2.m.i_after < r2.m.i_before - 2 * kRippleA);
  CHECK(r2.m.stable.value() == true);
  CHECK_THAT(r2.m.M_after / r2.m.M_before, Catch::Matchers::WithinRel(kGoktanRatio, kLoadDropRel));
  // Its adjustment takes longer than scheme 1's.
  CHECK(r2.m.t_adjust > r1.m.t_adjust + 1.0);

  // Both: the drive followed its reference, and the fluctuation of the drum shaft torque
  // and of the mesh force falls with the load.
  for (const Run* r : {&r1, &r2}) {
    CHECK(r->summary["drive"]["followed_reference"].get<bool>());
    CHECK(r->m.Tcd_after < r->m.Tcd_before);
    CHECK(r->m.Tcd_rms_after < r->m.Tcd_rms_before);
    CHECK(r->m.F_rms_after < r->m.F_rms_before);
  }
}

TEST_CASE("Closed loop: naive feedback with scheme 1 runs away to the speed limit", "[scenario]") {
  // 200 r/min/s: see scenarios/closed_loop.cpp for the arithmetic.
  SchemeFlags f;
  SchemeMetrics m;
  double w_op = 0;
  nlohmann::json j = runScheme(
      testOptions("closed1", 3.0), f,
      [&](const DriveTrain& t, double I) {
        w_op = t.model().op.w_m;
        return makeClosedLoop(t.model(), Supervisor::NaiveScheme1, I, 200 * kRpm,
                              t.equivalentInertia(), 1.0, 0.10, 3.0);
      },
      &m);
  const double n_limit = 1.1 * w_op / kRpm;
  // The hard-seam load alone needs about 1409 r/min (docs/parameters.md); the loop reaches the
  // 1485 r/min limit.
  CHECK(j["supervisor"]["t_trigger_s"].get<double>() > 1.0);
  CHECK(j["supervisor"]["t_limit_s"].get<double>() > 0);
  CHECK(j["supervisor"]["n_ref_max_rpm"].get<double>() >= n_limit - 1e-6);
  CHECK(j["statistics"]["n_m_rpm"]["max"].get<double>() > 1440.0);
}

TEST_CASE("Closed loop: scheme 2 stays stable and ends below the allowable current", "[scenario]") {
  SchemeFlags f;
  SchemeMetrics m;
  nlohmann::json j = runScheme(
      testOptions("closed2", 5.5), f,
      [&](const DriveTrain& t, double I) {
        return makeClosedLoop(t.model(), Supervisor::NaiveScheme2, I, 200 * kRpm,
                              t.equivalentInertia(), 1.0, 0.10, 5.5);
      },
      &m);
  CHECK(j["supervisor"]["t_limit_s"].get<double>() < 0);  // never at the speed limit
  CHECK(m.i_after < m.I_allow);
  CHECK(j["supervisor"]["scheme2_cycles"].get<int>() == 1);
}

TEST_CASE("Coordinated scheme: no i_rms excursion and faster than scheme 2", "[scenario]") {
  SchemeFlags f;
  SchemeMetrics m;
  runScheme(
      testOptions("coordinated", 4.0), f,
      [&](const DriveTrain& t, double I) {
        return makeCoordinated(t.model(), I, 0.10 * t.model().op.w_m / 1.0, t.equivalentInertia(),
                               1.0, 0.10, 4.0);
      },
      &m);
  constexpr double kRippleA = 0.5;  // the filtered current's steady ripple, as above
  CHECK(m.i_peak <= m.i_before + kRippleA);
  CHECK(m.i_after < m.I_allow);
  // Faster than scheme 2, whose schedule alone spans three 1 s ramps.
  CHECK(m.t_adjust < 3.0);
}
