// motor_bench: the induction motor of a model file alone on a load, DOL or DTC
// (src/app/motor_bench_app.h).
#include "app/mains.h"

int main(int argc, char** argv) {
  return shearer::motorBenchMain(argc, argv);
}
