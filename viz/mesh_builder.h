// Solids for display as SimTK::PolygonalMesh, in metres: extruded involute gears, tubes,
// boxes, cones and helical vanes. Faces are wound counter-clockwise seen from outside.
#pragma once

#include <Simbody.h>

#include "gear_profile.h"

namespace shearer::viz {

/// Adds an extruded spur gear between z0 and z1 (m), tooth 0 centred on +x. External teeth:
/// the gear is bored to radius `r_other` (m, 0: solid, < root radius). Internal teeth (a
/// ring): `r_other` is the outer rim radius (m, > root radius).
void addGear(SimTK::PolygonalMesh& mesh, const ToothForm& form, double r_other, double z0,
             double z1, int flank_levels = 6, int arc_points = 2);

/// Adds a tube (r_in = 0: a solid cylinder) about the z axis of frame X, from z0 to z1 (m).
void addTube(SimTK::PolygonalMesh& mesh, const SimTK::Transform& X, double r_in, double r_out,
             double z0, double z1, int segments);

/// Adds a box of half dimensions `half` (m) centred at the origin of frame X.
void addBox(SimTK::PolygonalMesh& mesh, const SimTK::Transform& X, const SimTK::Vec3& half);

/// Adds a closed cone along the z axis of frame X: base radius r (m) at z = 0, apex at
/// z = height (m).
void addCone(SimTK::PolygonalMesh& mesh, const SimTK::Transform& X, double r, double height,
             int segments);

/// Adds a helical vane about the z axis: radially from r_in to r_out (m), `thickness` (m)
/// across, from z0 to z1 (m) while its angle goes from theta0 to theta0 + wrap (rad).
void addHelicalVane(SimTK::PolygonalMesh& mesh, double r_in, double r_out, double thickness,
                    double z0, double z1, double theta0, double wrap, int samples);

}  // namespace shearer::viz
