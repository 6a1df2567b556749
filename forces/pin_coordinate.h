// The one generalized coordinate and speed of a Pin mobilizer, read straight from the State.
//
// MobilizedBody::getOneQ, getOneU and applyOneMobilityForce find the mobilizer's place in
// the matter subsystem's q and u at every call (a lookup of the Model-stage cache, some 250
// instructions in Simbody's Release build, more than a mesh law). A force element that
// evaluates its law several times per step looks the places up once, when the system realizes
// Stage::Model (the matter subsystem realizes Model before the force subsystems), and reads
// q and u directly after that: the same numbers, bit for bit. q and u are state variables, so
// no stage needs to be realized to read them (docs/pitfalls.md #16 concerns cache entries).
// The State's q and u are contiguous (views into its Y): they are read through the data
// pointer, not Vector::operator[] (an out-of-line call and a virtual one).
#pragma once

#include <Simbody.h>

namespace shearer {

/// A Pin body's coordinate q (rad) and speed u (rad/s) with their places in the State found
/// once. The owning force element calls realizeModel() from its own realizeModel(); before
/// that (or for Ground, which has no coordinate) every read goes through the MobilizedBody.
class PinCoordinate {
 public:
  PinCoordinate() = default;
  explicit PinCoordinate(const SimTK::MobilizedBody& body) : body_(body) {}

  /// Finds the places of q and u in the matter subsystem's vectors; state realized to Model
  /// for the matter subsystem. A no-op for Ground.
  void realizeModel(const SimTK::State& s) {
    if (body_.isGround()) return;
    subsystem_ = body_.getMatterSubsystem().getMySubsystemIndex();
    q_ = body_.getFirstQIndex(s);
    u_ = body_.getFirstUIndex(s);
  }

  /// The body's coordinate, rad.
  double getQ(const SimTK::State& s) const {
    return q_.isValid() ? s.getQ(subsystem_).getContiguousScalarData()[q_] : body_.getOneQ(s, 0);
  }
  /// The body's speed, rad/s.
  double getU(const SimTK::State& s) const {
    return u_.isValid() ? s.getU(subsystem_).getContiguousScalarData()[u_] : body_.getOneU(s, 0);
  }
  /// Adds the generalized force `f` (N m) on the body's mobility to `mobility_forces` (the
  /// matter subsystem's, indexed by u), as MobilizedBody::applyOneMobilityForce does.
  void applyMobilityForce(const SimTK::State& s, double f, SimTK::Vector& mobility_forces) const {
    if (u_.isValid())
      mobility_forces[u_] += f;
    else
      body_.applyOneMobilityForce(s, 0, f, mobility_forces);
  }

  /// The body itself.
  const SimTK::MobilizedBody& getBody() const { return body_; }

 private:
  SimTK::MobilizedBody body_;
  SimTK::SubsystemIndex subsystem_;
  SimTK::QIndex q_;
  SimTK::UIndex u_;
};

}  // namespace shearer
