// The exact flux of an analytic surface's Gaussian curvature through a face of a mesh that
// approximates it: the reference of the compare study (studies/compare.h) and the field of
// the `exact` field model (reconstruction/surface_fields.h).
#pragma once

#include "core/vec.h"
#include "surfaces/surface.h"

namespace gg {

// Exact integral of K over the projection (closest_point) of the triangle (p0, p1, p2)
// onto the surface: over the barycentric domain, K(X) times the area element
// |(e1 x e2) . n| / det(I + d S) of the projection X = closest(x), x = X + d n
// (dx = (I + d S) dX), det(I + d S) = 1 + d tr S + d^2 K; the 7-point degree-5 rule on
// 4^levels sub-triangles. Accuracy at levels = 2, measured on icospheres against
// Girard's spherical excess (tests/test_compare.cpp): relative error per face 1e-7
// (regular) / 9e-7 (irregular) on the 20 faces of a level-0 icosphere, 7e-9 / 2.4e-8 at
// level 1, 3e-12 / 3e-11 at level 3: it falls like h^5 to h^6 (the rule's degree).
double exact_face_flux(const Surface& surface, const Vec3& p0, const Vec3& p1, const Vec3& p2, int levels);

}  // namespace gg
