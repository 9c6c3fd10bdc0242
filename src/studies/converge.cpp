// Convergence studies, docs/model.md section 8 (see converge.h).
#include "studies/converge.h"

#include <boost/math/quadrature/gauss.hpp>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "core/error.h"
#include "geometry/compensated_sum.h"
#include "geometry/curvature.h"
#include "mesh/halfedge_mesh.h"
#include "geometry/triangle_quadrature.h"
#include "mesh/load.h"
#include "mesh/subdivide.h"
#include "reconstruction/reconstructed_surface.h"
#include "smooth/surface_integrator.h"
#include "studies/compare.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

bool is_icosphere_surface(const Surface& s) { return s.name() == "sphere" || s.name() == "ellipsoid"; }

int default_start(const Surface& s) { return is_icosphere_surface(s) ? 2 : 16; }

// Mean length over the face edges (each interior edge counted once per side; on a
// closed mesh this is the mean edge length).
double mean_face_edge_length(const HalfedgeMesh& mesh) {
  double sum = 0;
  const Index F = mesh.num_faces();
  for (Index f = 0; f < F; ++f)
    for (int i = 0; i < 3; ++i)
      sum += norm(mesh.position(mesh.tail(3 * f + (i + 1) % 3)) - mesh.position(mesh.tail(3 * f + i)));
  return F ? sum / (3.0 * F) : 0.0;
}

}  // namespace

ConvergeQuantity parse_converge_quantity(const std::string& name) {
  if (name == "pointwise") return ConvergeQuantity::pointwise;
  if (name == "weak") return ConvergeQuantity::weak;
  if (name == "force") return ConvergeQuantity::force;
  if (name == "trajectory") return ConvergeQuantity::trajectory;
  if (name == "integrated_turning" || name == "holonomy") return ConvergeQuantity::holonomy;
  if (name == "spin") return ConvergeQuantity::spin;
  throw UsageError("unknown quantity '" + name +
                   "' (pointwise, weak, force, trajectory, integrated_turning (alias holonomy) or spin)");
}

const char* to_string(ConvergeQuantity q) {
  switch (q) {
    case ConvergeQuantity::pointwise: return "pointwise";
    case ConvergeQuantity::weak: return "weak";
    case ConvergeQuantity::force: return "force";
    case ConvergeQuantity::trajectory: return "trajectory";
    case ConvergeQuantity::holonomy: return "integrated_turning";
    case ConvergeQuantity::spin: return "spin";
  }
  return "?";
}

bool depends_on_field_model(ConvergeQuantity q) {
  return q != ConvergeQuantity::pointwise && q != ConvergeQuantity::weak;
}

double weak_test_function(const Vec3& p) { return std::exp(p.x / 3.0) * (1.0 + 0.5 * p.z) + p.y * p.y / 5.0; }

double weak_reference_integral(const Surface& surface) {
  if (const auto* rs = dynamic_cast<const ReconstructedSurface*>(&surface)) {
    // Over the patches of S_h: the degree-5 rule on 16 sub-triangles of each chart.
    CompensatedSum total;
    for (Index f = 0; f < rs->num_faces(); ++f)
      total.add(integrate_reference_triangle(2, [&](double b1, double b2) {
        const PatchPoint P = rs->evaluate(f, b1, b2);
        return P.K * weak_test_function(P.X) * P.area_element;
      }));
    return total.value();
  }
  using Rule = boost::math::quadrature::gauss<double, 20>;
  const ParameterDomain d = surface.domain();
  constexpr int kPanels = 16;
  const double du = (d.u_max - d.u_min) / kPanels, dv = (d.v_max - d.v_min) / kPanels;
  CompensatedSum total;
  for (int i = 0; i < kPanels; ++i) {
    const double u0 = d.u_min + i * du;
    for (int j = 0; j < kPanels; ++j) {
      const double v0 = d.v_min + j * dv;
      total.add(Rule::integrate(
          [&](double u) {
            return Rule::integrate(
                [&](double v) {
                  const Vec3 p = surface.point(u, v);
                  const double dA = norm(cross(surface.point_du(u, v), surface.point_dv(u, v)));
                  return surface.gaussian_curvature(p) * weak_test_function(p) * dA;
                },
                v0, v0 + dv);
          },
          u0, u0 + du));
    }
  }
  return total.value();
}

std::vector<int> converge_resolutions(const Surface& surface, const ConvergeOptions& o) {
  if (o.levels < 2) throw InputError("--levels must be at least 2 (an order needs two levels)");
  const bool ico = is_icosphere_surface(surface);
  const int start = o.start_level < 0 ? default_start(surface) : o.start_level;
  if (ico ? start > kMaxIcosphereLevel : (start < kMinSegments || start > kMaxSegments))
    throw InputError("--start-level " + std::to_string(start) + " out of range (" +
                     (ico ? "icosphere level 0.." + std::to_string(kMaxIcosphereLevel)
                          : "grid segments " + std::to_string(kMinSegments) + ".." + std::to_string(kMaxSegments)) +
                     ")");
  if (o.levels > 30) throw InputError("--levels " + std::to_string(o.levels) + " is too large");
  // Faces of the first level: 20 * 4^level for icospheres; for grids counted on a mesh
  // of at most 64 segments and scaled by the square of the resolution ratio (faces grow
  // like resolution^2), so a huge start is rejected without being generated.
  double first_faces = 20.0 * std::pow(4.0, start);
  if (!ico) {
    const int probe = std::min(start, 64);
    first_faces = double(generate_mesh(surface, {probe, false, 1}).triangles.size()) * (double(start) / probe) *
                  (double(start) / probe);
  }
  const double finest = first_faces * std::pow(4.0, o.levels - 1);
  if (finest > kMaxConvergeFaces)
    throw InputError("--levels " + std::to_string(o.levels) + " from start " + std::to_string(start) +
                     ": the finest mesh would have ~" + std::to_string(static_cast<long long>(finest)) +
                     " faces, more than the limit " + std::to_string(static_cast<long long>(kMaxConvergeFaces)));
  std::vector<int> res;
  for (int k = 0; k < o.levels; ++k) res.push_back(ico ? start + k : start << k);
  if (!ico && res.back() > kMaxSegments)
    throw InputError("--levels: the finest grid would need " + std::to_string(res.back()) + " segments (max " +
                     std::to_string(kMaxSegments) + ")");
  return res;
}

double fitted_order(const std::vector<double>& h, const std::vector<double>& e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < h.size() && i < e.size(); ++i) {
    if (!(e[i] > 0) || !(h[i] > 0)) continue;
    const double x = std::log(h[i]), y = std::log(e[i]);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
    ++n;
  }
  const double den = n * sxx - sx * sx;
  if (n < 2 || !(den > 0)) return std::numeric_limits<double>::quiet_NaN();
  return (n * sxy - sx * sy) / den;
}

namespace {

// The reference smooth path of the smooth-geometry study, computed once for all levels.
struct SmoothReference {
  Vec3 x0, v0, marked0;  // marked0: the marked radius at the start, J v0 / |v0|
  SmoothTrajectory path;
};

// One level of a smooth-geometry study (see converge.h).
void smooth_level(const Surface& reference, const HalfedgeMesh& mesh, const ConvergeOptions& o, double weak_exact,
                  const SmoothReference* ref, ConvergeLevel& L) {
  const ReconstructedSurface S = ReconstructedSurface::build(mesh, o.jets);
  switch (o.quantity) {
    case ConvergeQuantity::pointwise: {
      double e = 0;
      for (Index v = 0; v < mesh.num_vertices(); ++v) {
        const VertexJet& j = S.jets().vertex[v];
        if (!j.valid) continue;
        e = std::max(e, std::abs(j.gaussian_curvature() - reference.gaussian_curvature(reference.closest_point(mesh.position(v)))));
      }
      L.errors.push_back(e);
      break;
    }
    case ConvergeQuantity::weak:
      L.errors.push_back(std::abs(weak_reference_integral(S) - weak_exact));
      break;
    case ConvergeQuantity::force: {
      const double scale = std::abs(o.spin_momentum) * norm(ref->v0);
      double sq = 0, area = 0;
      for (Index f = 0; f < mesh.num_faces(); ++f) {
        const PatchPoint P = S.evaluate(f, 1.0 / 3, 1.0 / 3);
        const double a = S.face_area(f, 0);
        const double e = scale * (P.K - reference.gaussian_curvature(reference.closest_point(P.X)));
        sq += a * e * e;
        area += a;
      }
      L.errors.push_back(std::sqrt(sq / area));
      break;
    }
    default: {
      SmoothDiskOptions so;
      so.mass = o.mass;
      so.spin_momentum = o.spin_momentum;
      so.sample_dt = o.time / 400;
      so.marked = ref->marked0;
      so.spin_rate = o.spin_momentum;  // I_a = 1, as compare's default
      const SmoothTrajectory p = integrate_smooth_disk(S, ref->x0, ref->v0, o.time, so);
      if (o.quantity == ConvergeQuantity::spin) {
        const Vec3 xr = ref->path.samples.back().position;
        const Vec3 n = reference.normal(reference.closest_point(xr));
        const Vec3 a = ref->path.samples.back().marked, b0 = p.samples.back().marked;
        const Vec3 b = normalized(b0 - dot(b0, n) * n);
        L.errors.push_back(std::abs(std::atan2(dot(n, cross(a, b)), dot(a, b))));
      } else if (o.quantity == ConvergeQuantity::trajectory) {
        double m = 0;
        const std::size_t n = std::min(p.samples.size(), ref->path.samples.size());
        for (std::size_t i = 0; i < n; ++i) m = std::max(m, norm(p.samples[i].position - ref->path.samples[i].position));
        L.errors.push_back(norm(p.samples.back().position - ref->path.samples.back().position));
        L.max_distances.push_back(std::max(m, L.errors.back()));
      } else {
        L.errors.push_back(std::abs(p.samples.back().holonomy - ref->path.samples.back().holonomy));
      }
      break;
    }
  }
}

// The study over levels produced by make_level(k) against `reference`.
ConvergeResult run_study(const Surface& reference, const std::vector<int>& res, const ConvergeOptions& o,
                         const std::function<TriangleSoup(std::size_t)>& make_level, const HalfedgeMesh* start_mesh) {
  if (!(o.time > 0) || !std::isfinite(o.time)) throw InputError("--time must be positive and finite");
  if (o.fields.empty()) throw InputError("no field model given");
  ConvergeResult r;
  r.surface = reference.spec();
  r.quantity = o.quantity;
  r.irregular = o.irregular;
  r.time = o.time;
  const bool per_model = depends_on_field_model(o.quantity);
  if (o.smooth_geometry)
    r.series.push_back({"smooth", {}, 0});
  else if (per_model)
    for (FieldModelKind k : o.fields) r.series.push_back({to_string(k), {}, 0});
  else
    r.series.push_back({"curvature", {}, 0});
  const double weak_exact = o.quantity == ConvergeQuantity::weak ? weak_reference_integral(reference) : 0.0;
  // The start (the same at every level): explicit, or the default start of the surface
  // (of the base mesh for a mesh file).
  ConvergeOptions oo = o;
  if (per_model && !o.explicit_start) {
    if (!(o.speed > 0) || !std::isfinite(o.speed)) throw InputError("--speed must be positive and finite");
    if (reference.has_parametrisation())
      ::gg::default_start(reference, o.speed, oo.position, oo.velocity);
    else
      default_start_on_mesh(*start_mesh, reference, o.speed, oo.position, oo.velocity);
    oo.explicit_start = true;
  }
  std::optional<SmoothReference> ref;
  if (o.smooth_geometry && per_model) {
    ref.emplace();
    ref->x0 = reference.closest_point(oo.position);
    const Vec3 n = reference.normal(ref->x0);
    ref->v0 = oo.velocity - dot(oo.velocity, n) * n;
    if (!(norm(ref->v0) > 0)) throw InputError("--velocity has no part tangent to the surface at the start");
    ref->v0 = ref->v0 * (norm(oo.velocity) / norm(ref->v0));
    ref->marked0 = normalized(cross(n, ref->v0));
    SmoothDiskOptions so;
    so.mass = o.mass;
    so.spin_momentum = o.spin_momentum;
    so.sample_dt = o.time / 400;
    so.marked = ref->marked0;
    so.spin_rate = o.spin_momentum;
    ref->path = integrate_smooth_disk(reference, ref->x0, ref->v0, o.time, so);
  }

  for (std::size_t k = 0; k < res.size(); ++k) {
    TriangleSoup soup = make_level(k);
    if (o.progress) o.progress(int(k), int(res.size()), soup.triangles.size());
    const LoadedMesh m = load_soup(std::move(soup), {}, reference.spec());
    const HalfedgeMesh& mesh = m.mesh;
    ConvergeLevel L;
    L.resolution = res[k];
    L.faces = mesh.num_faces();
    L.h = mean_face_edge_length(mesh);
    if (o.smooth_geometry) {
      smooth_level(reference, mesh, o, weak_exact, ref ? &*ref : nullptr, L);
      r.levels.push_back(std::move(L));
      continue;
    }
    switch (o.quantity) {
      case ConvergeQuantity::pointwise: {
        const Curvature c = compute_curvature(mesh);
        L.errors.push_back(compare_with_surface(mesh, c, reference).max);
        break;
      }
      case ConvergeQuantity::weak: {
        AngleDefectAndArea c;
        compute_angle_defect_and_area(mesh, c);
        CompensatedSum s;
        for (Index v = 0; v < mesh.num_vertices(); ++v)
          if (c.angle_defect[v] != 0) s.add(c.angle_defect[v] * weak_test_function(mesh.position(v)));
        L.errors.push_back(std::abs(s.value() - weak_exact));
        break;
      }
      default: {
        CompareOptions co;
        co.fields = o.fields;
        co.time = o.time;
        co.mass = o.mass;
        co.spin_momentum = o.spin_momentum;
        co.speed = o.speed;
        // The default start of an analytic surface is left to compare (the same point at
        // every level); a mesh file's is the one computed above from the base mesh.
        co.explicit_start = o.explicit_start || !reference.has_parametrisation();
        co.position = oo.position;
        co.velocity = oo.velocity;
        co.jets = o.jets;
        co.field_errors = o.quantity == ConvergeQuantity::force;
        const CompareResult cr = compare_with_surface(reference, mesh, co);
        for (const FieldComparison& c : cr.fields) {
          double e = 0;
          if (o.quantity == ConvergeQuantity::force) e = c.force_l2;
          else if (o.quantity == ConvergeQuantity::trajectory) {
            e = c.distance_at_end;
            L.max_distances.push_back(c.max_distance);
          }
          else if (o.quantity == ConvergeQuantity::spin) e = std::abs(c.spin_direction_error);
          else e = std::abs(c.holonomy_difference);
          L.errors.push_back(e);
        }
        break;
      }
    }
    r.levels.push_back(std::move(L));
  }

  std::vector<double> h;
  for (const ConvergeLevel& L : r.levels) h.push_back(L.h);
  for (std::size_t s = 0; s < r.series.size(); ++s) {
    std::vector<double> e;
    for (const ConvergeLevel& L : r.levels) e.push_back(L.errors[s]);
    for (std::size_t k = 0; k + 1 < e.size(); ++k) {
      const double p = (e[k] > 0 && e[k + 1] > 0) ? std::log(e[k] / e[k + 1]) / std::log(h[k] / h[k + 1])
                                                  : std::numeric_limits<double>::quiet_NaN();
      r.series[s].observed_orders.push_back(p);
    }
    r.series[s].fitted_order = fitted_order(h, e);
    if (o.quantity == ConvergeQuantity::trajectory) {
      std::vector<double> m;
      for (const ConvergeLevel& L : r.levels) m.push_back(L.max_distances[s]);
      r.series[s].max_distance_fitted_order = fitted_order(h, m);
    }
  }
  return r;
}

}  // namespace

ConvergeResult run_convergence_study(const Surface& surface, const ConvergeOptions& o) {
  if (!(o.time > 0) || !std::isfinite(o.time)) throw InputError("--time must be positive and finite");
  if (o.fields.empty()) throw InputError("no field model given");
  const std::vector<int> res = converge_resolutions(surface, o);
  return run_study(surface, res, o, [&](std::size_t k) { return generate_mesh(surface, {res[k], o.irregular, o.seed}); },
                   nullptr);
}

std::vector<int> mesh_converge_subdivisions(std::size_t base_faces, const ConvergeOptions& o) {
  if (o.levels < 2) throw InputError("--levels must be at least 2 (an order needs two levels)");
  if (o.levels > 30) throw InputError("--levels " + std::to_string(o.levels) + " is too large");
  const int start = o.start_level < 0 ? 1 : o.start_level;
  if (start > 12) throw InputError("--start-level " + std::to_string(start) + " out of range (subdivisions 0..12)");
  const double finest = double(base_faces) * std::pow(4.0, start + o.levels - 1);
  if (finest > kMaxConvergeFaces)
    throw InputError("--levels " + std::to_string(o.levels) + " from " + std::to_string(start) +
                     " subdivision(s): the finest mesh would have ~" + std::to_string(static_cast<long long>(finest)) +
                     " faces, more than the limit " + std::to_string(static_cast<long long>(kMaxConvergeFaces)) +
                     "; give fewer --levels or a lower --start-level");
  std::vector<int> res;
  for (int k = 0; k < o.levels; ++k) res.push_back(start + k);
  return res;
}

ConvergeResult run_mesh_convergence_study(const HalfedgeMesh& base, const std::string& label, const ConvergeOptions& o) {
  if (o.irregular) throw UsageError("--irregular is for a surface spec, not for a mesh file");
  const std::vector<int> res = mesh_converge_subdivisions(base.num_faces(), o);
  ReconstructedSurface reference = ReconstructedSurface::build(base, o.jets);
  reference.set_label(label);
  // Levels: subdivided from the previous one; every vertex placed on S_h through its chart.
  SubdividedMesh current = subdivision_level_zero(base);
  int at = 0;
  auto make_level = [&](std::size_t k) {
    while (at < res[k]) current = subdivide_once(current), ++at;
    TriangleSoup soup = current.soup;
    for (std::size_t v = 0; v < soup.positions.size(); ++v)
      if (current.vertex_parent[v] != kInvalidIndex)
        soup.positions[v] = reference.point_at(current.vertex_parent[v], current.vertex_chart[v][0], current.vertex_chart[v][1]);
    return soup;
  };
  ConvergeResult r = run_study(reference, res, o, make_level, &base);
  r.surface = reference.spec();
  return r;
}

}  // namespace gg
