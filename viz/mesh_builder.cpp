#include "mesh_builder.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "forces/constants.h"

namespace shearer::viz {
namespace {

using SimTK::Vec3;

int vertex(SimTK::PolygonalMesh& m, const SimTK::Transform& X, const Vec3& p) {
  return m.addVertex(X * p);
}

void face(SimTK::PolygonalMesh& m, std::initializer_list<int> v) {
  SimTK::Array_<int> f;
  for (int i : v) f.push_back(i);
  m.addFace(f);
}

/// A planar quad given by four positions, with the winding that makes its normal point
/// along `outward` (its own vertices: flat faces need no shared normals).
void flatQuad(SimTK::PolygonalMesh& m, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
              const Vec3& outward) {
  const Vec3 n = SimTK::cross(b - a, c - a) + SimTK::cross(c - a, d - a);
  const int ia = m.addVertex(a), ib = m.addVertex(b), ic = m.addVertex(c), id = m.addVertex(d);
  if (SimTK::dot(n, outward) >= 0)
    face(m, {ia, ib, ic, id});
  else
    face(m, {id, ic, ib, ia});
}

/// A fan of triangles over a convex planar polygon, normal along `outward`.
void flatFan(SimTK::PolygonalMesh& m, const std::vector<Vec3>& p, const Vec3& outward) {
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Vec3 n = SimTK::cross(p[i] - p[0], p[i + 1] - p[0]);
    const int a = m.addVertex(p[0]), b = m.addVertex(p[i]), c = m.addVertex(p[i + 1]);
    if (SimTK::dot(n, outward) >= 0)
      face(m, {a, b, c});
    else
      face(m, {c, b, a});
  }
}

Vec3 polar(double r, double a, double z) {
  return Vec3(r * std::cos(a), r * std::sin(a), z);
}

}  // namespace

void addGear(SimTK::PolygonalMesh& mesh, const ToothForm& form, double r_other, double z0,
             double z1, int flank_levels, int arc_points) {
  const ToothLevels L = toothLevels(form, flank_levels);
  const std::vector<Point2> outline = gearOutline(form, flank_levels, arc_points);
  const int n = static_cast<int>(L.radius.size());
  const int block = 2 * n + 2 * arc_points;  // outline points per tooth (gearOutline order)
  const int count = static_cast<int>(outline.size());
  const double r_root = rootRadius(form);
  if (form.internal ? !(r_other > r_root) : !(r_other >= 0 && r_other < r_root))
    throw std::invalid_argument(form.internal ? "gear: rim radius must exceed the root radius"
                                              : "gear: bore radius must lie below the root radius");
  // Side walls: shared vertices along the outline so the flanks shade smoothly.
  std::vector<int> lo(count), hi(count);
  for (int i = 0; i < count; ++i) {
    lo[i] = mesh.addVertex(Vec3(outline[i].x, outline[i].y, z0));
    hi[i] = mesh.addVertex(Vec3(outline[i].x, outline[i].y, z1));
  }
  for (int i = 0; i < count; ++i) {
    const int j = (i + 1) % count;
    // The outline runs counter-clockwise; the material is inside it for external teeth and
    // outside it (towards the rim) for internal ones.
    if (form.internal)
      face(mesh, {lo[j], lo[i], hi[i], hi[j]});
    else
      face(mesh, {lo[i], lo[j], hi[j], hi[i]});
  }
  // Caps: each tooth as a ladder of quads between its flank levels (plus the tip arc for
  // external teeth), then the band between the root circle and the bore or rim.
  const double pitch = kTwoPi / form.z;
  std::vector<double> root_angles;
  for (int side = 0; side < 2; ++side) {
    const double z = side == 0 ? z1 : z0;
    const Vec3 out(0, 0, side == 0 ? 1 : -1);
    for (int k = 0; k < form.z; ++k) {
      const double c = k * pitch;
      for (int i = 0; i + 1 < n; ++i)
        flatQuad(mesh, polar(L.radius[i], c - L.half_angle[i], z),
                 polar(L.radius[i + 1], c - L.half_angle[i + 1], z),
                 polar(L.radius[i + 1], c + L.half_angle[i + 1], z),
                 polar(L.radius[i], c + L.half_angle[i], z), out);
      if (!form.internal) {
        // The tip arc lies outside the chord of the last level.
        std::vector<Vec3> tip;
        for (int a = 0; a < arc_points + 2; ++a) {
          const int idx = k * block + n - 1 + a;
          tip.push_back(Vec3(outline[idx].x, outline[idx].y, z));
        }
        flatFan(mesh, tip, out);
      }
    }
    // Root boundary in order of angle: each tooth's base chord, then its root arc.
    std::vector<Point2> root;
    for (int k = 0; k < form.z; ++k) {
      const int b = k * block;
      root.push_back(outline[b]);  // base of the leading flank
      // Base of the trailing flank, then the root arc up to the next tooth.
      for (int a = 0; a <= arc_points; ++a) root.push_back(outline[b + 2 * n + arc_points - 1 + a]);
    }
    const int nr = static_cast<int>(root.size());
    root_angles.clear();
    for (const Point2& p : root) root_angles.push_back(std::atan2(p.y, p.x));
    for (int i = 0; i < nr; ++i) {
      const Point2 p = root[i], q = root[(i + 1) % nr];
      flatQuad(mesh, Vec3(p.x, p.y, z), polar(r_other, root_angles[i], z),
               polar(r_other, root_angles[(i + 1) % nr], z), Vec3(q.x, q.y, z), out);
    }
  }
  // Bore or rim wall, on the same angles as the caps' edge so no seam opens.
  if (r_other > 0) {
    const int seg = static_cast<int>(root_angles.size());
    std::vector<int> a(seg), b(seg);
    for (int i = 0; i < seg; ++i) {
      a[i] = mesh.addVertex(polar(r_other, root_angles[i], z0));
      b[i] = mesh.addVertex(polar(r_other, root_angles[i], z1));
    }
    for (int i = 0; i < seg; ++i) {
      const int j = (i + 1) % seg;
      if (form.internal)
        face(mesh, {a[i], a[j], b[j], b[i]});  // rim: normal outwards
      else
        face(mesh, {a[j], a[i], b[i], b[j]});  // bore: normal towards the axis
    }
  }
}

void addTube(SimTK::PolygonalMesh& mesh, const SimTK::Transform& X, double r_in, double r_out,
             double z0, double z1, int segments) {
  if (!(r_out > r_in && r_in >= 0 && z1 > z0 && segments >= 3))
    throw std::invalid_argument("tube: need 0 <= r_in < r_out, z0 < z1, segments >= 3");
  std::vector<int> oa(segments), ob(segments), ia(segments), ib(segments);
  for (int i = 0; i < segments; ++i) {
    const double t = kTwoPi * i / segments;
    oa[i] = vertex(mesh, X, polar(r_out, t, z0));
    ob[i] = vertex(mesh, X, polar(r_out, t, z1));
    if (r_in > 0) {
      ia[i] = vertex(mesh, X, polar(r_in, t, z0));
      ib[i] = vertex(mesh, X, polar(r_in, t, z1));
    }
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    face(mesh, {oa[i], oa[j], ob[j], ob[i]});
    if (r_in > 0) face(mesh, {ia[j], ia[i], ib[i], ib[j]});
  }
  for (int side = 0; side < 2; ++side) {
    const double z = side == 0 ? z1 : z0;
    const Vec3 out = X.R() * Vec3(0, 0, side == 0 ? 1 : -1);
    for (int i = 0; i < segments; ++i) {
      const double t0 = kTwoPi * i / segments, t1 = kTwoPi * (i + 1) / segments;
      if (r_in > 0)
        flatQuad(mesh, X * polar(r_in, t0, z), X * polar(r_out, t0, z), X * polar(r_out, t1, z),
                 X * polar(r_in, t1, z), out);
      else
        flatFan(mesh, {X * Vec3(0, 0, z), X * polar(r_out, t0, z), X * polar(r_out, t1, z)}, out);
    }
  }
}

void addBox(SimTK::PolygonalMesh& mesh, const SimTK::Transform& X, const Vec3& h) {
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Vec3 c[4];
      const double su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        c[k][axis] = sign * h[axis];
        c[k][u] = su[k] * h[u];
        c[k][v] = sv[k] * h[v];
      }
      Vec3 out(0);
      out[axis] = sign;
      flatQuad(mesh, X * c[0], X * c[1], X * c[2], X * c[3], X.R() * out);
    }
}

void addCone(SimTK::PolygonalMesh& mesh, const SimTK::Transform& X, double r, double height,
             int segments) {
  const int apex = vertex(mesh, X, Vec3(0, 0, height));
  std::vector<int> rim(segments);
  for (int i = 0; i < segments; ++i) rim[i] = vertex(mesh, X, polar(r, kTwoPi * i / segments, 0));
  for (int i = 0; i < segments; ++i) face(mesh, {rim[i], rim[(i + 1) % segments], apex});
  std::vector<Vec3> base;
  for (int i = 0; i < segments; ++i) base.push_back(X * polar(r, kTwoPi * i / segments, 0));
  flatFan(mesh, base, X.R() * Vec3(0, 0, -1));
}

void addHelicalVane(SimTK::PolygonalMesh& mesh, double r_in, double r_out, double thickness,
                    double z0, double z1, double theta0, double wrap, int samples) {
  if (!(r_out > r_in && r_in > 0 && thickness > 0 && samples >= 2))
    throw std::invalid_argument("vane: need 0 < r_in < r_out, thickness > 0, samples >= 2");
  // Cross-section corners, counter-clockwise seen along +z: hub trailing, tip trailing, tip
  // leading, hub leading.
  const double r[4] = {r_in, r_out, r_out, r_in};
  const double side[4] = {-1, -1, 1, 1};
  std::vector<std::array<int, 4>> ring(samples);
  std::vector<std::array<Vec3, 4>> pos(samples);
  for (int s = 0; s < samples; ++s) {
    const double u = static_cast<double>(s) / (samples - 1);
    const double z = z0 + (z1 - z0) * u, t = theta0 + wrap * u;
    for (int k = 0; k < 4; ++k) {
      pos[s][k] = polar(r[k], t + side[k] * 0.5 * thickness / r[k], z);
      ring[s][k] = mesh.addVertex(pos[s][k]);
    }
  }
  for (int s = 0; s + 1 < samples; ++s)
    for (int k = 0; k < 4; ++k) {
      const int l = (k + 1) % 4;
      face(mesh, {ring[s][k], ring[s][l], ring[s + 1][l], ring[s + 1][k]});
    }
  flatQuad(mesh, pos[0][0], pos[0][1], pos[0][2], pos[0][3], Vec3(0, 0, -1));
  const auto& e = pos[samples - 1];
  flatQuad(mesh, e[0], e[1], e[2], e[3], Vec3(0, 0, 1));
}

}  // namespace shearer::viz
