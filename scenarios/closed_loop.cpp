// closed_loop: the paper's Fig. 8 as a controller. The seam hardens at --t-harden; the
// supervisor watches the filtered RMS current against the allowable value and applies the
// chosen scheme. With scheme 1 and naive feedback it raises the speed reference while
// i_rms is above the allowable value.
//
// Why scheme 1 runs away (default model, rates in r/min/s): the hard-seam load alone needs
// about 1400-1410 r/min for i_rms to fall to 176 A (M_d ~ n^-2). While the speed rises at
// rate R the motor also supplies J_total dw/dt = 8.6 kg m^2 * R * 2 pi / 60, about 180 N m
// at R = 200, which the current shows as load; and the chip depth follows the speed only
// after one pick interval (0.67 s at 30 r/min), so the load falls late. The loop keeps
// raising for that interval: the overshoot is about R * 0.67 s + J R / (dT/dn), which at
// R = 200 r/min/s carries the speed past 1485 r/min, the limit. At R = 50 it settles near
// the required speed.
//
// The verdict of a closed-loop run is the control objective's: i_rms below the allowable
// value (less a margin) from some time on to the end, for at least the last second; with it
// the time above the allowable value, the peak, and whether the speed reference ran to its
// limit (src/app/scheme_run.h).
#include "app/mains.h"
#include "video/video_extension.h"

int main(int argc, char** argv) {
  return shearer::closedLoopMain(argc, argv, shearer::makeVideoExtension);
}
