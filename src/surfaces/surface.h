// Analytic surfaces of docs/model.md section 7 (plane, sphere, ellipsoid, torus, cylinder,
// cone, saddle, catenoid): exact point, unit normal, Gaussian curvature and closest
// point, plus mesh generators with every vertex exactly on the surface. The smooth
// reference (integrators, comparisons) and the generators share these objects.
// Specs as in CLI.md: "NAME:key=value,...", e.g. "torus:a=2,b=1".
//
// Every surface also has a (u, v) parametrisation point(u, v) over domain(), with
// exact first derivatives, oriented so that point_du x point_dv points along normal()
// (outward on closed surfaces). The concrete classes and their conventions (where the
// patch sits, what u and v mean) are in surfaces/analytic_surfaces.h.
#pragma once

#include <memory>
#include <string>

#include "core/soup.h"

namespace gg {

// The rectangle [u_min, u_max] x [v_min, v_max] of a parametrisation; a periodic
// direction wraps (u_max is u_min again).
struct ParameterDomain {
  double u_min = 0, u_max = 1, v_min = 0, v_max = 1;
  bool u_periodic = false, v_periodic = false;
};

class Surface {
 public:
  virtual ~Surface() = default;
  // Surface name as in a spec: "sphere", "torus", ...
  virtual std::string name() const = 0;
  // Canonical spec with every parameter, e.g. "torus:a=2,b=1".
  virtual std::string spec() const = 0;
  // Closest point on the surface to p (or, where no closed form exists, a projection
  // accurate to ~1e-14 for points near the surface). Patches (plane, cylinder, cone,
  // saddle, catenoid) project onto the whole surface they are cut from, not onto the
  // bounded patch: see analytic_surfaces.h.
  virtual Vec3 closest_point(const Vec3& p) const = 0;
  // Unit normal at a point on the surface (outward for closed surfaces).
  virtual Vec3 normal(const Vec3& on_surface) const = 0;
  // Gaussian curvature at a point on the surface.
  virtual double gaussian_curvature(const Vec3& on_surface) const = 0;
  // Signed distance-like residual of the implicit equation, scaled to a length: zero on
  // the surface, positive on the side the normal points to. Exact signed distance for
  // plane, sphere, cylinder, torus and cone; F / |grad F| (exact to first order near
  // the surface) for ellipsoid, saddle and catenoid. Used by tests to check that
  // generated vertices lie on it.
  virtual double distance(const Vec3& p) const = 0;
  // Is the surface closed (sphere, ellipsoid, torus)?
  virtual bool closed() const = 0;
  // A characteristic length (radius, size of the patch): the scale for tolerances.
  virtual double scale() const = 0;

  // --- second fundamental form (docs/model.md sections 1, 7) --------------------------------
  // Shape operator S at a point on the surface applied to a vector: S w = D_w n, the
  // derivative of the unit normal field normal() along the tangent part of w (w is
  // first projected onto the tangent plane; the result is tangent). S is the symmetric
  // tangent map P (Hess F) P / |grad F| of any implicit equation F = 0 with
  // n = grad F / |grad F|. Sign: for normal() outward on a sphere of radius R, S = P / R.
  // det S on the tangent plane is gaussian_curvature(). Where the normal is undefined
  // (the cone's apex) returns zero.
  virtual Vec3 shape_operator(const Vec3& on_surface, const Vec3& w) const = 0;
  // II(v, v) = v . S v. A curve on the surface with velocity v has normal acceleration
  // a . n = -II(v, v) (differentiate n . x' = 0 along the curve).
  double second_fundamental_form(const Vec3& on_surface, const Vec3& v) const {
    return dot(v, shape_operator(on_surface, v));
  }

  // --- parametrisation ---------------------------------------------------------------
  virtual ParameterDomain domain() const = 0;
  virtual Vec3 point(double u, double v) const = 0;
  virtual Vec3 point_du(double u, double v) const = 0;
  virtual Vec3 point_dv(double u, double v) const = 0;
  // normalize(point_du x point_dv); equals normal(point(u, v)) where regular.
  Vec3 parametric_normal(double u, double v) const;
  // False for a surface without a global parametrisation (the reconstructed surface of a
  // mesh, reconstruction/reconstructed_surface.h): domain() and point*() then throw.
  virtual bool has_parametrisation() const { return true; }

  // True if p lies past the edge of the surface: its closest point is on the boundary and
  // p is outside. Analytic patches are integrated on the whole surface they are cut from,
  // so for them never; the reconstructed surface of a mesh with boundary ends there.
  virtual bool beyond_boundary(const Vec3& p) const {
    (void)p;
    return false;
  }
};

// Throws UsageError for unknown names, unknown keys or invalid values (e.g. R <= 0).
// "NAME" alone gives the defaults of CLI.md's examples (sphere:R=1, torus:a=2,b=1, ...).
std::unique_ptr<Surface> parse_surface(const std::string& spec);

struct GenerateOptions {
  int resolution = 8;          // icosphere subdivision level for spheres; else segments
  bool irregular = false;      // seeded jitter along the surface
  unsigned long long seed = 1;
};

// Resolution limits: icosphere levels 0..kMaxIcosphereLevel (20 * 4^n faces); grid
// segments kMinSegments..kMaxSegments along the longest parameter direction.
inline constexpr int kMaxIcosphereLevel = 10;
inline constexpr int kMinSegments = 3;
inline constexpr int kMaxSegments = 4096;
// Quality kept by --irregular: no corner angle of a jittered mesh falls below this (or
// below the smallest angle of the regular mesh, if that is already smaller).
inline constexpr double kIrregularMinAngleDegrees = 15.0;

// A mesh of the surface, outward oriented on closed surfaces, every vertex exactly on
// it. Throws UsageError for a resolution out of range.
//   sphere, ellipsoid: icosphere of level `resolution` (the ellipsoid scales the unit
//     icosphere by (a, b, c));
//   torus, cylinder, catenoid, plane, saddle: structured (u, v) grid, every quad split
//     by the same diagonal (valence 6 inside), `resolution` segments along the longest
//     direction and the other in proportion (near-isotropic triangles);
//   cone: apex as one vertex, rings of vertices whose count grows in proportion to
//     their radius (near-isotropic triangles), `resolution` segments around the base.
// irregular: each vertex moved by a seeded random offset along the surface (in the
// parameter domain, or tangentially and re-projected for icospheres) of up to ~0.35
// of the local edge length; boundary vertices only along their boundary, corners and
// the cone apex not at all. A move is kept only if every incident face keeps its
// orientation (agrees with the surface normal at its centroid) and a minimum angle of
// kIrregularMinAngleDegrees. Same seed, same mesh: the random numbers are portable
// (mt19937_64 with our own mapping to [0, 1)); positions may differ in the last bit
// where the platform's sin/cos do.
TriangleSoup generate_mesh(const Surface& surface, const GenerateOptions& options);

// The unit icosphere: icosahedron subdivided `level` times, new vertices on the unit
// sphere, outward. Throws UsageError for a level outside 0..kMaxIcosphereLevel.
TriangleSoup unit_icosphere(int level);

}  // namespace gg
