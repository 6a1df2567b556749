// What is drawn of a drive train: the model's own geometry (involute gears with the model's
// tooth numbers, module and face width, the carrier, the drum with its vanes and picks, the
// motor rotor) as SimTK::DecorativeMesh on the train's bodies, and the per-frame data taken
// from a Simbody State: body poses and mesh forces.
#pragma once

#include <Simbody.h>

#include <string>
#include <vector>

#include "system/drive_train.h"

namespace shearer::viz {

/// Parts that can be shown, as bits of a PartSet.
enum class Part : unsigned {
  Motor = 1u << 0,    ///< motor rotor (with the lumped parallel stages when none are explicit)
  Stages = 1u << 1,   ///< explicit parallel stages: their gears and shafts
  Sun = 1u << 2,      ///< sun gear and its shaft
  Planets = 1u << 3,  ///< planet gears
  Ring = 1u << 4,     ///< ring gear
  Carrier = 1u << 5,  ///< carrier plate, planet pins, output shaft
  Drum = 1u << 6,     ///< drum hub, helical vanes, end ring and picks
};

/// Bits of all the parts together.
constexpr unsigned kAllParts = (1u << 7) - 1;

/// A selection of parts.
class PartSet {
 public:
  /// Everything.
  PartSet() = default;
  explicit PartSet(unsigned bits) : bits_(bits) {}
  /// Parses a comma-separated list of part names (motor, stages, sun, planets, ring,
  /// carrier, drum) and groups (all, gearbox = all but the drum, gears =
  /// stages+sun+planets+ring, planetary = sun+planets+ring+carrier). Throws
  /// std::invalid_argument naming an unknown entry.
  static PartSet parse(const std::string& list);
  bool has(Part p) const { return (bits_ & static_cast<unsigned>(p)) != 0; }
  unsigned bits() const { return bits_; }
  /// Names of the parts in the set, comma separated.
  std::string str() const;

 private:
  unsigned bits_ = kAllParts;
};

/// Where a pair of teeth meets: the pitch point of one mesh, fixed in a frame (the carrier or
/// the housing), with the force that colours the teeth around it.
struct ContactSpot {
  const GearMesh* mesh = nullptr;  ///< the mesh whose force is shown
  SimTK::MobilizedBody frame;      ///< frame the pitch point is fixed in
  SimTK::Vec3 p_F;                 ///< pitch point at mid face width in that frame, m
  /// Mesh force at the operating point, N (the colour scale), signed as the model's force on
  /// the loaded flank; a load of the other sign means the teeth touch on their other flank.
  double F_ref = 1;
  double radius = 0;  ///< how far around the pitch point teeth are coloured, m
};

/// Bound of everything a part can sweep while it moves: a cylinder about a fixed axis parallel
/// to z, in the housing frame.
struct SweptBound {
  SimTK::Vec3 axis;       ///< a point of the axis (z = 0), m
  double radius = 0;      ///< m
  double z0 = 0, z1 = 0;  ///< axial extent, m
};

/// One drawn solid on one body.
struct SceneItem {
  Part part = Part::Sun;
  std::string name;           ///< e.g. "planet 2", for messages
  SimTK::MobilizedBody body;  ///< the body it moves with
  /// Geometry in the body frame (getMesh(), getTransform(), getColor()).
  SimTK::DecorativeMesh mesh{SimTK::PolygonalMesh()};
  /// The same solid with far fewer triangles, for small views (in the frame of `mesh`, with
  /// its transform): gears as discs at the pitch circle, coarser round parts. Empty: not
  /// drawn in small views (markers).
  SimTK::PolygonalMesh coarse;
  double specular = 0.4;      ///< specular strength, -
  std::vector<int> contacts;  ///< indices into TrainScene::contacts() that colour it
  SweptBound bound;
};

/// Per-frame data from a State: everything the renderer needs, copied so that it can be drawn
/// later or on another thread.
struct SceneFrame {
  double t = 0;                        ///< simulated time, s
  std::vector<SimTK::Transform> X_GB;  ///< pose of each item's body in the housing frame
  std::vector<SimTK::Vec3> contact_p;  ///< pitch point of each contact spot, housing frame, m
  std::vector<double> contact_load;    ///< mesh force / F_ref of each contact spot, -
};

/// The drawn train: built once from a DriveTrain and its model.
class TrainScene {
 public:
  /// Builds the geometry of every part from the train's model.
  explicit TrainScene(const DriveTrain& train);

  const std::vector<SceneItem>& items() const { return items_; }
  const std::vector<ContactSpot>& contacts() const { return contacts_; }

  /// Drawing phase of a gear item: angle of its tooth 0 centre in its body frame, rad
  /// (chosen so that the drawn teeth mesh in the zero configuration, all q = 0).
  double toothPhase(const std::string& item_name) const;
  /// The item of a given name (throws std::out_of_range).
  const SceneItem& item(const std::string& name) const;
  /// Marker of a gear item (named "<gear> marker"): a dark stud on the gear's front face in
  /// the direction of its tooth 0; its centre in the gear's body frame, m.
  SimTK::Vec3 markerCentre(const std::string& gear_name) const;

  /// Poses and mesh loads from `s` (realized to Velocity at least).
  SceneFrame capture(const SimTK::State& s) const;

  /// Axial positions chosen for display, m: the planetary's mid plane is z = 0, the input
  /// side (stages, motor) towards +z, the output side (carrier plate, drum) towards -z.
  double drumFrontZ() const { return drum_front_z_; }
  double faceFrontZ() const { return face_front_z_; }

 private:
  void addItem(Part part, const std::string& name, const SimTK::MobilizedBody& body,
               const SimTK::PolygonalMesh& mesh, const SimTK::Transform& X_BD,
               const SimTK::Vec3& color, double specular, const SweptBound& bound,
               const SimTK::PolygonalMesh& coarse);
  void addMarker(Part part, const std::string& gear, const SimTK::MobilizedBody& body, double theta,
                 double radius, double size, double z_face);
  void buildPlanetary(const DriveTrain& train);
  void buildStages(const DriveTrain& train);
  void buildMotor(const DriveTrain& train);
  void buildDrum(const DriveTrain& train);

  std::vector<SceneItem> items_;
  std::vector<ContactSpot> contacts_;
  std::vector<std::pair<std::string, double>> phases_;
  std::vector<std::pair<std::string, SimTK::Vec3>> markers_;
  double face_front_z_ = 0;   ///< front face of the planetary gears, m
  double input_front_z_ = 0;  ///< front of the input side built so far, m
  double drum_front_z_ = 0;   ///< front face of the drum, m
};

}  // namespace shearer::viz
