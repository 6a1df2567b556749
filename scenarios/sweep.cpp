// sweep: one scenario over a grid of flag values, one simulation per core, one row per run in
// a results table; resumable, and sliceable into shards (src/app/sweep_app.h).
#include "app/mains.h"

int main(int argc, char** argv) {
  return shearer::sweepMain(argc, argv);
}
