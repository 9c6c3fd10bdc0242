// Discrete against smooth, docs/model.md section 8: see compare.h.
#include "studies/compare.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <limits>
#include <random>

#include "core/error.h"
#include "dynamics/locate.h"
#include "dynamics/walk.h"
#include "reconstruction/reconstructed_surface.h"
#include "reconstruction/surface_fields.h"
#include "smooth/surface_integrator.h"

namespace gg {

bool explicit_start_given(bool position_given, bool velocity_given, bool speed_given) {
  if (position_given != velocity_given) throw UsageError("--position and --velocity go together");
  if (!position_given) return false;
  if (speed_given) throw UsageError("--speed cannot be combined with --position / --velocity");
  return true;
}

void check_start_velocity(const Vec3& velocity) {
  if (!(norm(velocity) > 0)) throw InputError("--velocity is zero: the disk needs a speed");
}

using std::numbers::pi;

CompareSamples parse_compare_samples(const std::string& name) {
  if (name == "centroids") return CompareSamples::centroids;
  if (name == "random") return CompareSamples::random;
  throw UsageError("unknown --samples '" + name + "' (expected centroids or random)");
}

void default_start(const Surface& surface, double speed, Vec3& position, Vec3& velocity) {
  const ParameterDomain d = surface.domain();
  // Irrational fractions of the domain: never a vertex of a structured grid.
  const double fu = 0.6 * (std::sqrt(5.0) - 1) / 2, fv = 0.5 + 0.03 * std::sqrt(2.0);  // 0.3708, 0.5424
  const double u = d.u_min + fu * (d.u_max - d.u_min), v = d.v_min + fv * (d.v_max - d.v_min);
  position = surface.point(u, v);
  const Vec3 eu = normalized(surface.point_du(u, v)), ev = normalized(surface.point_dv(u, v));
  velocity = speed * normalized(std::cos(0.3) * eu + std::sin(0.3) * ev);
}

void default_start_on_mesh(const HalfedgeMesh& mesh, const Surface& surface, double speed, Vec3& position,
                           Vec3& velocity) {
  if (mesh.num_faces() == 0) throw InputError("the mesh has no faces");
  Index f = Index(std::floor(0.6 * (std::sqrt(5.0) - 1) / 2 * mesh.num_faces()));
  if (const auto* rs = dynamic_cast<const ReconstructedSurface*>(&surface); rs && rs->num_faces() == mesh.num_faces()) {
    // The best-resolved face: the smallest largest |principal curvature| at its corners
    // times its longest edge (lowest index on ties), so that a scan's default path starts
    // where the mesh resolves its curvature.
    double best = std::numeric_limits<double>::infinity();
    for (Index g = 0; g < mesh.num_faces(); ++g) {
      const Triangle& t = mesh.triangle(g);
      double k = 0, l = 0;
      for (int i = 0; i < 3; ++i) {
        const VertexJet& j = rs->jets().vertex[t[i]];
        k = std::max({k, std::abs(j.k1), std::abs(j.k2)});
        l = std::max(l, norm(mesh.position(t[(i + 1) % 3]) - mesh.position(t[i])));
      }
      if (k * l < best) best = k * l, f = g;
    }
  }
  const Triangle& t = mesh.triangle(f);
  const Vec3 p0 = mesh.position(t[0]), e1 = mesh.position(t[1]) - p0, e2 = mesh.position(t[2]) - p0;
  position = surface.closest_point(p0 + 0.29 * e1 + 0.33 * e2);
  const Vec3 n = surface.normal(position);
  const Vec3 ex = normalized(e1 - dot(e1, n) * n), ey = cross(n, ex);
  velocity = speed * normalized(std::cos(0.3) * ex + std::sin(0.3) * ey);
}

namespace {

double wrap_pi(double a) { return std::remainder(a, 2 * pi); }

// Collects the walk's samples: positions at the interval samples, chi over all samples.
class CompareSink final : public WalkSampleSink {
 public:
  CompareSink(const WalkSurface& s, double dt) : surface_(s), dt_(dt) {}
  void on_sample(const WalkSample& sample) override {
    const WalkState& st = sample.state;
    const double q = st.holonomy - std::arg(st.velocity);
    if (first_) {
      q_prev_ = q;
      chi_ = 0;
      first_ = false;
    } else {
      chi_ += wrap_pi(q - q_prev_);
      q_prev_ = q;
    }
    if (sample.kind == SampleKind::start || sample.kind == SampleKind::interval) {
      const long long k = std::llround(st.t / dt_);
      if (std::abs(st.t - double(k) * dt_) <= 1e-9 * dt_) interval_.push_back({k, surface_.position_3d(st)});
    }
    last_position_ = surface_.position_3d(st);
    last_t_ = st.t;
  }
  struct Interval {
    long long k;
    Vec3 x;
  };
  std::vector<Interval> interval_;
  double chi_ = 0, last_t_ = 0;
  Vec3 last_position_;

 private:
  const WalkSurface& surface_;
  double dt_;
  bool first_ = true;
  double q_prev_ = 0;
};

}  // namespace

// Longest path compare_with_surface accepts, in bounding-box diagonals of the mesh.
constexpr double kMaxPathInDiagonals = 1e5;

CompareResult compare_with_surface(const Surface& surface, const HalfedgeMesh& mesh, const CompareOptions& o) {
  if (!(o.mass > 0) || !std::isfinite(o.mass)) throw InputError("--mass must be positive and finite");
  if (!std::isfinite(o.spin_momentum)) throw InputError("--spin-momentum must be finite");
  if (!(o.axial_inertia > 0) || !std::isfinite(o.axial_inertia))
    throw InputError("--axial-inertia must be positive and finite");
  if (!(o.time > 0) || !std::isfinite(o.time)) throw InputError("--time must be positive and finite");
  if (o.trajectory_samples < 1) throw InputError("trajectory samples must be at least 1");
  if (o.fields.empty()) throw InputError("no field model to compare");
  if (mesh.num_faces() == 0) throw InputError("the mesh has no faces");
  const auto* reconstruction = dynamic_cast<const ReconstructedSurface*>(&surface);
  if (reconstruction && reconstruction->num_faces() != mesh.num_faces()) reconstruction = nullptr;  // of another mesh
  CompareResult r;
  // J v = n x v on both sides only if the mesh is oriented like the surface's normal. A
  // reconstruction is oriented like its mesh by construction; where it folds (a mesh too
  // coarse for its curvature) the faces are counted, not refused.
  const bool reconstructed = dynamic_cast<const ReconstructedSurface*>(&surface) != nullptr;
  if (reconstruction) {
    const std::vector<Index> folded = reconstruction->folded_faces();
    r.folded_faces = folded.size();
    if (!folded.empty()) r.first_folded_face = folded.front();
  }
  for (Index f = 0; f < mesh.num_faces() && !reconstruction; ++f) {
    const Vec3 p0 = mesh.position(mesh.tail(3 * f)), p1 = mesh.position(mesh.tail(3 * f + 1)),
               p2 = mesh.position(mesh.tail(3 * f + 2));
    const Vec3 x = (p0 + p1 + p2) / 3.0;
    if (!(dot(cross(p1 - p0, p2 - p0), surface.normal(surface.closest_point(x))) > 0)) {
      if (reconstructed) {
        if (r.folded_faces++ == 0) r.first_folded_face = f;
        continue;
      }
      throw InputError("face " + std::to_string(f) + " of the mesh is oriented against the surface normal of " +
                       surface.spec());
    }
  }
  r.surface = surface.spec();
  r.vertices = mesh.num_vertices();
  r.faces = mesh.num_faces();
  {
    double sum = 0;  // mean over edges (each once)
    for (const Index h : mesh.edge_index().edge_halfedge)  // in edge order (the sum's order)
      sum += norm(mesh.position(mesh.head(h)) - mesh.position(mesh.tail(h)));
    r.mean_edge_length = mesh.num_edges() ? sum / mesh.num_edges() : 0;
  }

  // Start on the smooth surface.
  Vec3 x0, v0;
  if (o.explicit_start) {
    if (!is_finite(o.position) || !is_finite(o.velocity)) throw InputError("--position / --velocity must be finite");
    x0 = surface.closest_point(o.position);
    const Vec3 n = surface.normal(x0);
    v0 = o.velocity - dot(o.velocity, n) * n;
    if (!(norm(v0) > 0)) throw InputError("--velocity has no part tangent to the surface at the start");
    v0 = v0 * (norm(o.velocity) / norm(v0));
  } else {
    if (!(o.speed > 0) || !std::isfinite(o.speed)) throw InputError("--speed must be positive and finite");
    if (surface.has_parametrisation())
      default_start(surface, o.speed, x0, v0);
    else
      default_start_on_mesh(mesh, surface, o.speed, x0, v0);
  }
  r.start_position = x0;
  r.start_velocity = v0;
  const double speed = norm(v0);
  // Refuse runs nobody means (exit 1, before any integration): a path longer than
  // kMaxPathInDiagonals bounding-box diagonals of the mesh. The smooth integrator takes
  // about 100 steps per unit of path on a unit sphere (7e5 steps/s on one core), so the
  // limit is about a minute of it; --time 1e300 would otherwise never end.
  {
    Vec3 lo = mesh.position(0), hi = lo;
    for (Index v = 1; v < mesh.num_vertices(); ++v) {
      const Vec3& p = mesh.position(v);
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const double diagonal = norm(hi - lo);
    const double path = o.time * speed;
    if (!(path <= kMaxPathInDiagonals * diagonal)) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "--time %.6g at speed %.6g is a path of %.3g bounding-box diagonals (%.3g), more than %.0e; "
                    "choose a shorter --time",
                    o.time, speed, path / diagonal, diagonal, kMaxPathInDiagonals);
      throw InputError(buf);
    }
  }
  const double force_scale = std::abs(o.spin_momentum) * speed;

  // Sample points (one per face) and exact curvature there; exact flux per face.
  std::vector<std::array<double, 2>> bary(mesh.num_faces(), {1.0 / 3, 1.0 / 3});
  if (o.samples == CompareSamples::random) {
    std::mt19937_64 rng(o.sample_seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (auto& b : bary) {
      double r1 = U(rng), r2 = U(rng);
      if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
      b = {r1, r2};
    }
  }
  std::vector<double> K_exact(mesh.num_faces()), flux_exact(mesh.num_faces()), area(mesh.num_faces());
  double total_area = 0, total_flux = 0;
  for (Index f = 0; f < mesh.num_faces() && o.field_errors; ++f) {
    const Vec3 p0 = mesh.position(mesh.tail(3 * f)), p1 = mesh.position(mesh.tail(3 * f + 1)),
               p2 = mesh.position(mesh.tail(3 * f + 2));
    const Vec3 x = p0 + bary[f][0] * (p1 - p0) + bary[f][1] * (p2 - p0);
    K_exact[f] = surface.gaussian_curvature(surface.closest_point(x));
    flux_exact[f] = exact_face_flux(surface, p0, p1, p2, o.flux_quadrature_levels);
    area[f] = 0.5 * norm(cross(p1 - p0, p2 - p0));
    total_area += area[f];
    total_flux += flux_exact[f];
  }
  r.exact_total_flux = total_flux;

  // The smooth trajectory (independent of the field model).
  const double dt = o.time / o.trajectory_samples;
  SmoothDiskOptions so;
  so.mass = o.mass;
  so.spin_momentum = o.spin_momentum;
  so.sample_dt = dt;
  // The marked radius starts along the start face's first edge on both sides (the mesh
  // walk's psi0 = 0 in that face's frame): that edge, projected onto the smooth tangent
  // plane at x0.
  Index start_face = kInvalidIndex;
  {
    const FaceFrames frames = FaceFrames::build(mesh);
    start_face = closest_point_on_mesh(frames, x0).face;
    so.marked = frames.x_axis(start_face);
  }
  so.spin_rate = o.spin_momentum / o.axial_inertia;
  const SmoothTrajectory smooth = integrate_smooth_disk(surface, x0, v0, o.time, so);
  r.smooth_steps = smooth.steps;

  double min_edge = std::numeric_limits<double>::infinity();
  for (Index h = 0; h < mesh.num_interior_halfedges(); ++h)
    min_edge = std::min(min_edge, norm(mesh.position(mesh.tail(mesh.next(h))) - mesh.position(mesh.tail(h))));

  for (const FieldModelKind kind : o.fields) {
    FieldComparison c;
    c.kind = kind;
    FieldSources sources;
    sources.reconstruction = reconstruction;
    sources.jets = o.jets;
    sources.reference = reconstruction ? nullptr : &surface;
    if (kind == FieldModelKind::exact && reconstruction)
      throw UsageError("--field exact needs an analytic surface; the smooth side of a mesh file is its "
                       "reconstruction, whose field model is jet");
    const FieldModel field = build_field_model(mesh, kind, sources);
    double force_sq = 0, density_sq = 0;
    for (Index f = 0; f < mesh.num_faces() && o.field_errors; ++f) {
      const double e = force_scale * std::abs(field.field_at(f, bary[f][0], bary[f][1]) - K_exact[f]);
      c.force_max = std::max(c.force_max, e);
      force_sq += area[f] * e * e;
      const double df = std::abs(field.flux(f) - flux_exact[f]);
      c.flux_max = std::max(c.flux_max, df);
      const double dd = force_scale * df / area[f];
      c.flux_density_max = std::max(c.flux_density_max, dd);
      density_sq += area[f] * dd * dd;
    }
    if (o.field_errors) {
      c.force_l2 = std::sqrt(force_sq / total_area);
      c.flux_density_l2 = std::sqrt(density_sq / total_area);
    }

    const DiskParameters disk{o.mass, o.spin_momentum, o.axial_inertia};
    const WalkSurface ws = WalkSurface::build(mesh, field, disk, Vec3{});
    WalkState start = start_state(ws, x0, v0);
    // The mesh disk's marked radius starts along the smooth one's (psi0 = 0 when the walk
    // starts in the face whose edge that is; another face of a tie at an edge or vertex
    // sees the same vector at another angle).
    if (start.face != start_face)
      start = start_state(ws, x0, v0, std::arg(ws.frames().vector_to_2d(start.face, so.marked)));
    {
      // A start on a mesh vertex has no face to start in and no incoming direction for
      // the straightest continuation: refused rather than resolved arbitrarily.
      const auto c = ws.frames().corners(start.face);
      auto cross2 = [](Complex u, Complex w) { return std::imag(std::conj(u) * w); };
      const Complex p = start.position;
      const double area2 = cross2(c[1] - c[0], c[2] - c[0]);
      const double l1 = cross2(p - c[0], c[2] - c[0]) / area2, l2 = cross2(c[1] - c[0], p - c[0]) / area2;
      const double l0 = 1 - l1 - l2;
      if (std::max({l0, l1, l2}) > 1 - 1e-9)
        throw InputError("the start lies on a vertex of the mesh (within 1e-9 of its edge length): move --position");
    }
    WalkLimits limits;
    limits.max_time = o.time;
    limits.crossing_cap_base = 1e7;
    limits.crossing_cap_per_time = 1e4 * speed / std::max(min_edge, 1e-300);
    WalkOptions wo;
    wo.sample_dt = dt;
    CompareSink sink(ws, dt);
    const WalkResult wr = walk(ws, start, limits, wo, &sink);
    c.stop_reason = to_string(wr.stop_reason);
    c.crossings = wr.crossings;
    c.vertex_events = wr.vertex_events;
    c.end_time = wr.final.t;
    c.holonomy_mesh = sink.chi_;
    for (const auto& s : sink.interval_) {
      if (s.k < 0 || std::size_t(s.k) >= smooth.samples.size()) continue;
      const SmoothSample& ss = smooth.samples[std::size_t(s.k)];
      c.max_distance = std::max(c.max_distance, norm(s.x - ss.position));
      if (o.keep_trajectories) {
        c.mesh_path.push_back({ss.t, s.x});
      }
    }
    // The smooth state at the walk's end time (T, or where it stopped).
    Vec3 smooth_end = smooth.samples.back().position, smooth_marked = smooth.samples.back().marked;
    double smooth_chi = smooth.samples.back().holonomy;
    if (c.end_time < o.time * (1 - 1e-12)) {
      SmoothDiskOptions so_end = so;
      so_end.sample_dt = 0;
      const SmoothTrajectory part = integrate_smooth_disk(surface, x0, v0, c.end_time, so_end);
      smooth_end = part.samples.back().position;
      smooth_chi = part.samples.back().holonomy;
      smooth_marked = part.samples.back().marked;
    }
    {
      // The mesh's marked radius at the end: psi in the final face's frame, in 3D, then
      // in the smooth tangent plane there; the signed angle from the smooth one.
      const Vec3 um = ws.frames().vector_to_3d(wr.final.face, std::polar(1.0, wr.final.psi));
      const Vec3 n = surface.normal(surface.closest_point(smooth_end));
      const Vec3 a = normalized(smooth_marked - dot(smooth_marked, n) * n), b = normalized(um - dot(um, n) * n);
      c.spin_direction_error = std::atan2(dot(n, cross(a, b)), dot(a, b));
    }
    c.distance_at_end = norm(sink.last_position_ - smooth_end);
    c.max_distance = std::max(c.max_distance, c.distance_at_end);
    c.holonomy_smooth = smooth_chi;
    c.holonomy_difference = c.holonomy_mesh - c.holonomy_smooth;
    if (o.keep_trajectories) {
      c.mesh_path.push_back({sink.last_t_, sink.last_position_});
      for (const SmoothSample& ss : smooth.samples)
        if (ss.t <= c.end_time * (1 + 1e-12)) c.smooth_path.push_back({ss.t, ss.position});
    }
    r.fields.push_back(std::move(c));
  }
  return r;
}

}  // namespace gg
