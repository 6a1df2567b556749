// The main() of each executable, compiled once in src/app/mains.cpp: scenarios/*.cpp hold one
// call each and include nothing heavier than this header, so the option structs, CLI11,
// nlohmann::json and Simbody are compiled once for all thirteen executables, not in each.
#pragma once

#include <memory>

namespace shearer {

class RunExtension;

/// Makes the extension that adds the video flags and observer to a run (scenarios/video/),
/// or null for none.
using ExtensionFactory = std::unique_ptr<RunExtension> (*)();

/// The executables that take the run options and a video: each registers its options, the
/// extension's flags where its declaration places them, parses argc/argv and runs its
/// program. Return the exit code (README.md, "Exit codes").
int steadyCutMain(int argc, char** argv, ExtensionFactory video);
int scheme1Main(int argc, char** argv, ExtensionFactory video);
int scheme2Main(int argc, char** argv, ExtensionFactory video);
int coordinatedMain(int argc, char** argv, ExtensionFactory video);
int closedLoopMain(int argc, char** argv, ExtensionFactory video);
int compareMain(int argc, char** argv, ExtensionFactory video);

/// The executables without a video; the same contract.
int calibrateMain(int argc, char** argv);
int faultStudyMain(int argc, char** argv);
int meshStiffnessMain(int argc, char** argv);
int modalMain(int argc, char** argv);
int motorBenchMain(int argc, char** argv);
/// sweep, with its subcommand "merge".
int sweepMain(int argc, char** argv);

}  // namespace shearer
