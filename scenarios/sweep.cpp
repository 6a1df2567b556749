// sweep: one scenario over a grid of flag values, one simulation per core, one row per run in
// a results table; resumable, and sliceable into shards (src/app/sweep_app.h).
#include "app/sweep_app.h"

int main(int argc, char** argv) {
  using namespace shearer;
  SweepOptions o;
  CLI::App app{SweepOptions::kTitle};
  addOptions(app, o);
  CLI::App* merge = app.add_subcommand("merge", "join shard folders into one table");
  addOptions(*merge, o.merge);
  if (const int rc = parseOrExplain(app, argc, argv); rc >= 0) return rc;
  return guardedMain(SweepOptions::kName, [&] {
    return merge->parsed() ? sweepMergeProgram(o.merge) : sweepProgram(o);
  });
}
