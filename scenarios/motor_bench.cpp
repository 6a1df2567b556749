// motor_bench: the induction motor of a model file alone on a load, DOL or DTC
// (src/app/motor_bench_app.h).
#include "app/motor_bench_app.h"

int main(int argc, char** argv) {
  using namespace shearer;
  MotorBenchOptions o;
  return optionsMain(argc, argv, o, nullptr, [&] { return motorBenchProgram(o); });
}
