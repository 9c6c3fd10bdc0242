// The JSON reports of the commands (report/report.h). The field lists are CLI.md's contract:
// change them only together with tests/test_cli_*.cpp and tests/python.
#include "report/report.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "dynamics/locate.h"
#include "dynamics/walk.h"
#include "geometry/field_model.h"
#include "mesh/mesh_info.h"
#include "mesh/validate.h"
#include "reconstruction/reconstructed_surface.h"
#include "reconstruction/smooth_walk.h"
#include "reconstruction/surface_fields.h"
#include "surfaces/surface.h"

namespace gg::report {
namespace {

using nlohmann::json;

json to_json(const Vec3& v) { return json::array({v.x, v.y, v.z}); }
json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// A number for a message: 3 significant digits (as the CLI's messages).
std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// A start point farther from the mesh than this many bounding-box diagonals is refused:
// its closest point is then meaningless as a "point near the mesh" (CLI.md, docs/model.md
// section 6, "Start").
constexpr double kMaxStartDistanceInDiagonals = 10.0;
// Refusal thresholds for runs nobody means (as gyrogauss simulate).
constexpr double kMaxSamples = 1e8;
constexpr double kMaxExpectedCrossings = 1e11;

// Energy error and the path, from the walk's samples: the rows go to the request's path
// (keep_path) and to its observer.
class ReportSink final : public WalkSampleSink {
 public:
  ReportSink(const WalkSurface& s, SimulatePath* path, SimulateObserver* observer)
      : surface_(s), path_(path), observer_(observer && observer->wants_rows() ? observer : nullptr) {}

  void on_sample(const WalkSample& sample) override {
    const WalkState& st = sample.state;
    const double e = surface_.energy(sample);
    if (sample.kind == SampleKind::start) {
      energy_initial_ = e;
      // The scale of the relative energy error: the larger of |E0| and the initial
      // kinetic energy (never zero: the speed is positive), so a potential offset that
      // makes E0 ~ 0 does not blow the ratio up.
      scale_ = std::max(std::abs(e), 0.5 * surface_.disk().mass * std::norm(st.velocity));
    }
    max_rel_error_ = std::max(max_rel_error_, std::abs(e - energy_initial_) / scale_);
    if (path_ || observer_) {
      const SimulateRow row{st.t, surface_.position_3d(st), st.face, surface_.velocity_3d(st), st.psi, e};
      if (path_) append(*path_, row);
      if (observer_) observer_->row(row, sample.kind);
    }
  }
  double energy_initial() const { return energy_initial_; }
  double max_relative_energy_error() const { return max_rel_error_; }

  static void append(SimulatePath& p, const SimulateRow& row) {
    p.t.push_back(row.t);
    p.position.push_back(row.position);
    p.face.push_back(row.face);
    p.velocity.push_back(row.velocity);
    p.psi.push_back(row.psi);
    p.energy.push_back(row.energy);
  }

 private:
  const WalkSurface& surface_;
  SimulatePath* path_;
  SimulateObserver* observer_;
  double energy_initial_ = 0, scale_ = 1, max_rel_error_ = 0;
};

// The JSON of simulate (CLI.md), mesh walk and smooth walk.
std::string simulate_json(const SimulateSummary& s) {
  json j = {
      {"final",
       {{"t", s.t}, {"position", to_json(s.position)}, {"velocity", to_json(s.velocity)}, {"face", s.face},
        {"psi", s.psi}}},
      {"crossings", s.crossings},
      {"vertex_events", s.vertex_events},
      {"boundary_events", s.boundary_events},
      {"stop_reason", s.stop_reason},
      {"energy_initial", s.energy_initial},
      {"energy_final", s.energy_final},
      {"max_relative_energy_error", s.max_relative_energy_error},
      {"start", {{"face", s.start_face}, {"position", to_json(s.start_position)},
                 {"velocity", to_json(s.start_velocity)}, {"distance_to_mesh", s.distance_to_mesh}}},
      {"holonomy", s.holonomy},
      {"speed_initial", s.speed_initial},
      {"speed_final", s.speed_final},
      {"field", s.field},
      {"geometry", s.smooth ? "smooth" : "mesh"},
      {"boundary", s.boundary},
  };
  if (s.smooth) {
    j["jet_degree"] = s.jet_degree;
    j["jet_fallbacks"] = s.jet_fallbacks;
    j["steps"] = s.steps;
  }
  return j.dump();
}

SimulateReport simulate_smooth(const HalfedgeMesh& mesh, const SimulateRequest& a) {
  const MeshExtent extent = mesh_extent(mesh);
  const double diagonal = norm(extent.bbox_max - extent.bbox_min);
  // A path of more than 1e5 bounding-box diagonals is refused (the smooth integrator runs
  // at ~1e4-1e5 steps per second on S_h: about a minute per 1e3 diagonals).
  const double path = *a.time * std::sqrt(norm2(a.velocity) + 2.0 * norm(a.gravity) * diagonal);
  if (!(path <= 1e5 * diagonal))
    throw InputError("--time " + short_number(*a.time) + " is a path of " + short_number(path / diagonal) +
                     " bounding-box diagonals on the smooth surface, more than 1e5; choose a shorter --time");
  if (a.sample_dt && *a.time / *a.sample_dt > 1e7)
    throw InputError("--time / --sample-dt asks for more than 1e7 samples of the smooth path");
  const ReconstructedSurface surface = ReconstructedSurface::build(mesh, a.jets);
  const Vec3 near = surface.closest_point(a.position);
  if (norm(near - a.position) > kMaxStartDistanceInDiagonals * diagonal)
    throw InputError("--position " + a.position_text + " is " + short_number(norm(near - a.position)) +
                     " from its closest point on the surface, more than " +
                     short_number(kMaxStartDistanceInDiagonals) + " bounding-box diagonals");
  SmoothWalkOptions o;
  o.mass = a.mass;
  o.spin_momentum = a.spin_momentum;
  o.axial_inertia = a.axial_inertia;
  o.gravity = a.gravity;
  o.time = *a.time;
  const bool wants_path = a.keep_path || (a.observer && a.observer->wants_path());
  o.sample_dt = a.sample_dt ? *a.sample_dt : (wants_path ? *a.time / 1000 : 0.0);
  const SmoothWalkResult r = walk_smooth(surface, a.position, a.velocity, o);
  SimulateReport out;
  if (a.observer) a.observer->begin(nullptr);
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const SmoothWalkSample& s = r.samples[k];
    const SimulateRow row{s.t, s.position, s.face, s.velocity, s.psi, s.energy};
    if (a.keep_path) ReportSink::append(out.path, row);
    if (a.observer)
      a.observer->row(row, k == 0 ? SampleKind::start : k + 1 == r.samples.size() ? SampleKind::end : SampleKind::interval);
  }
  if (a.observer) a.observer->end();
  const SmoothWalkSample& s0 = r.samples.front();
  const SmoothWalkSample& f = r.samples.back();
  SimulateSummary& s = out.summary;
  s.smooth = true;
  s.stop_reason = r.stop_reason;
  s.field = "reconstruction";
  s.boundary = "stop";
  s.t = f.t, s.position = f.position, s.velocity = f.velocity, s.face = f.face, s.psi = f.psi;
  s.holonomy = r.holonomy;
  s.start_face = s0.face, s.start_position = s0.position, s.start_velocity = s0.velocity;
  s.distance_to_mesh = norm(near - a.position);
  s.speed_initial = norm(s0.velocity), s.speed_final = norm(f.velocity);
  s.crossings = r.crossings, s.vertex_events = 0, s.boundary_events = r.boundary_events;
  s.energy_initial = r.energy_initial, s.energy_final = r.energy_final;
  s.max_relative_energy_error = r.max_relative_energy_error;
  s.steps = r.steps, s.jet_fallbacks = surface.jets().fallbacks, s.jet_degree = a.jets.degree;
  out.json = simulate_json(s);
  return out;
}

}  // namespace

bool parse_geometry(const std::string& name) {
  if (name == "mesh") return false;
  if (name == "smooth") return true;
  throw UsageError("unknown --geometry '" + name + "' (expected mesh or smooth)");
}

std::string info_json(const LoadedMesh& m) {
  const MeshInfo info = mesh_info(m.mesh);
  json comps = json::array();
  for (const auto& c : info.components)
    comps.push_back({{"vertices", c.vertices}, {"edges", c.edges}, {"faces", c.faces},
                     {"boundary_loops", c.boundary_loops}, {"euler_characteristic", c.euler_characteristic},
                     {"genus", c.genus}, {"closed", c.closed}, {"area", c.area}});
  json findings = json::array();
  for (const auto& f : m.report.validation.findings)
    findings.push_back({{"defect", defect_key(f.defect)}, {"count", f.count}, {"first", f.first},
                        {"fatal", f.fatal}, {"message", f.describe()}});
  const json j = {
      {"vertices", info.vertices},
      {"faces", info.faces},
      {"edges", info.edges},
      {"isolated_vertices", info.isolated_vertices},
      {"boundary_edges", info.boundary_edges},
      {"boundary_loops", info.boundary_loops},
      {"components", info.components.size()},
      {"euler_characteristic", info.euler_characteristic},
      {"genus", info.genus},
      {"closed", info.closed},
      // A mesh that reaches this point passed validation (or was repaired): manifold,
      // consistently oriented, outward on closed components, no degenerate faces.
      {"manifold", true},
      {"oriented", true},
      {"degenerate_faces", 0},
      {"area", info.area},
      {"min_edge_length", info.min_edge_length},
      {"mean_edge_length", info.mean_edge_length},
      {"max_edge_length", info.max_edge_length},
      {"bbox_min", to_json(info.bbox_min)},
      {"bbox_max", to_json(info.bbox_max)},
      {"format", m.report.format},
      {"meshes_merged", m.report.meshes_merged},
      {"polygons_triangulated", m.report.polygons_triangulated},
      {"welded_vertices", m.report.weld.merged()},
      {"findings", findings},
      {"repairs", m.report.repair.changes},
      {"per_component", comps},
  };
  return j.dump();
}

void check_simulate_request(const SimulateRequest& a) {
  // Usage first, then impossible values: the order of gyrogauss simulate.
  check_simulate_run_length(a);
  check_simulate_names(a);
  check_simulate_values(a);
}

void check_simulate_run_length(const SimulateRequest& a) {
  if (a.time.has_value() == a.crossings.has_value())
    throw UsageError("simulate needs exactly one of --time T or --crossings N");
}

void check_simulate_names(const SimulateRequest& a) {
  if (!is_finite(a.position)) throw UsageError("--position has a non-finite component");
  if (!is_finite(a.velocity)) throw UsageError("--velocity has a non-finite component");
  if (!is_finite(a.gravity)) throw UsageError("--gravity has a non-finite component");
  parse_field_model_kind(a.field);
  parse_boundary_policy(a.boundary);
  parse_geometry(a.geometry);
}

void check_simulate_values(const SimulateRequest& a) {
  const FieldModelKind kind = parse_field_model_kind(a.field);
  const BoundaryPolicy boundary = parse_boundary_policy(a.boundary);
  const bool smooth = parse_geometry(a.geometry);
  if (!a.reference.empty()) parse_surface(a.reference);
  if (kind == FieldModelKind::exact && a.reference.empty())
    throw UsageError("--field exact needs --reference SURFACE (the analytic surface the mesh approximates)");
  if (smooth) {
    if (a.crossings) throw UsageError("--geometry smooth walks for --time T (a smooth path has no face crossings to count to)");
    if (boundary == BoundaryPolicy::reflect) throw UsageError("--geometry smooth stops at a boundary: --boundary reflect is for the mesh walk");
    if (a.field != "face") throw UsageError("--geometry smooth feels the reconstructed surface's own K: --field is for the mesh walk");
  }
  if (!(a.mass > 0) || !std::isfinite(a.mass)) throw InputError("--mass must be positive and finite");
  if (!std::isfinite(a.spin_momentum)) throw InputError("--spin-momentum must be finite");
  if (!(a.axial_inertia > 0) || !std::isfinite(a.axial_inertia))
    throw InputError("--axial-inertia must be positive and finite");
  if (a.time && !(*a.time >= 0 && std::isfinite(*a.time)))
    throw InputError("--time must be non-negative and finite");
  if (a.crossings && *a.crossings < 0) throw InputError("--crossings must be non-negative");
  if (a.sample_dt && !(*a.sample_dt > 0 && std::isfinite(*a.sample_dt)))
    throw InputError("--sample-dt must be positive and finite");
  if (!(norm(a.velocity) > 0)) throw InputError("--velocity is zero: the disk needs a speed");
  // Derived scales must be doubles too: the charge-to-mass ratio L/m sets the cyclotron
  // frequency, m|v|^2 and m|g| the energy.
  if (!std::isfinite(a.spin_momentum / a.mass) || !std::isfinite(a.mass * norm2(a.velocity)) ||
      !std::isfinite(a.mass * norm(a.gravity) * 1e3))
    throw InputError("--mass, --spin-momentum, --velocity and --gravity overflow double precision together "
                     "(L/m, m|v|^2 or m|g| is not finite)");
  // Output and run length the user could not have meant: more than kMaxSamples rows.
  if (a.sample_dt && a.time && *a.time / *a.sample_dt > kMaxSamples)
    throw InputError("--time / --sample-dt asks for " + short_number(*a.time / *a.sample_dt) +
                     " samples, more than 1e8; choose a larger --sample-dt");
}

SimulateReport simulate(const HalfedgeMesh& mesh, const SimulateRequest& a) {
  check_simulate_request(a);
  if (parse_geometry(a.geometry)) return simulate_smooth(mesh, a);
  const FieldModelKind kind = parse_field_model_kind(a.field);
  const BoundaryPolicy boundary = parse_boundary_policy(a.boundary);
  std::unique_ptr<Surface> reference;
  if (!a.reference.empty()) reference = parse_surface(a.reference);
  FieldSources sources;
  sources.jets = a.jets;
  sources.reference = reference.get();

  const MeshExtent extent = mesh_extent(mesh);  // the scale for the guards below
  // Only what the walk reads (simulate reports none of the field's other arrays), given
  // to the surface, which reuses a constant field's values for its own lookahead.
  const DiskParameters disk{a.mass, a.spin_momentum, a.axial_inertia};
  const WalkSurface surface =
      WalkSurface::build(mesh, build_field_model(mesh, kind, sources, FieldArrays::values), disk, a.gravity);
  const double diagonal = norm(extent.bbox_max - extent.bbox_min);
  const MeshPoint near = closest_point_on_mesh(surface.frames(), a.position);
  // The rule (docs/model.md section 6, "Start"): refuse a start whose distance to its closest point on
  // the mesh exceeds 10 bounding-box diagonals, naming the distance and the limit. Not a
  // tighter bound (such as 10% of the diagonal): CLI.md takes "any point near the mesh",
  // and callers pass points on the analytic surface or its bounding sphere, which can lie
  // a fair part of a diagonal off a coarse mesh. The vectors are finite here.
  if (near.distance > kMaxStartDistanceInDiagonals * diagonal)
    throw InputError("--position " + a.position_text + " is " + short_number(near.distance) +
                     " from its closest point on the mesh, more than " +
                     short_number(kMaxStartDistanceInDiagonals) + " bounding-box diagonals (" +
                     short_number(kMaxStartDistanceInDiagonals) + " x " + short_number(diagonal) + " = " +
                     short_number(kMaxStartDistanceInDiagonals * diagonal) + ")");
  const WalkState start = start_state(surface, a.position, a.velocity);
  // A run of --time T crosses about T * speed / (mean edge) faces; refuse one that would
  // take hours at millions of crossings per second (use --crossings to ask for it).
  {
    const double vmax_estimate = std::sqrt(norm2(a.velocity) + 2.0 * norm(a.gravity) * diagonal);
    const double expected = a.time ? *a.time * vmax_estimate / std::max(extent.mean_edge_length, 1e-300) : 0.0;
    if (expected > kMaxExpectedCrossings)
      throw InputError("--time " + short_number(*a.time) + " would take about " + short_number(expected) +
                       " face crossings (more than 1e11); ask for them with --crossings N if you mean it");
  }
  WalkLimits limits;
  if (a.time) limits.max_time = *a.time;
  if (a.crossings) limits.max_crossings = std::uint64_t(*a.crossings);
  // Endless-loop guard: a path at the largest speed gravity allows over the mesh crosses
  // about speed / edge faces per unit time; allow 1e4 times that (orbits around a vertex
  // down to ~1e-3 of the shortest edge), plus 1e7.
  const double vmax = std::sqrt(norm2(a.velocity) + 2.0 * norm(a.gravity) * diagonal);
  limits.crossing_cap_base = 1e7;
  limits.crossing_cap_per_time = 1e4 * vmax / std::max(extent.min_edge_length, 1e-300);
  WalkOptions options;
  options.boundary = boundary;
  if (a.sample_dt) options.sample_dt = *a.sample_dt;

  SimulateReport out;
  ReportSink sink(surface, a.keep_path ? &out.path : nullptr, a.observer);
  if (a.observer) a.observer->begin(&limits);
  const WalkResult r = walk(surface, start, limits, options, &sink);
  if (a.observer) a.observer->end();
  const WalkState& f = r.final;
  SimulateSummary& s = out.summary;
  s.stop_reason = to_string(r.stop_reason);
  s.field = to_string(kind);
  s.boundary = to_string(boundary);
  s.t = f.t, s.position = surface.position_3d(f), s.velocity = surface.velocity_3d(f), s.face = f.face;
  s.psi = f.psi, s.holonomy = f.holonomy;
  s.start_face = start.face, s.start_position = surface.position_3d(start);
  s.start_velocity = surface.velocity_3d(start), s.distance_to_mesh = near.distance;
  s.speed_initial = std::abs(start.velocity), s.speed_final = std::abs(f.velocity);
  s.crossings = r.crossings, s.vertex_events = r.vertex_events, s.boundary_events = r.boundary_events;
  s.energy_initial = sink.energy_initial(), s.energy_final = surface.energy(f);
  s.max_relative_energy_error = sink.max_relative_energy_error();
  out.json = simulate_json(s);
  return out;
}

std::string compare_json(const CompareResult& r, const CompareOptions& o, const CompareContext& c) {
  json j = {{"surface", r.surface},
            {"resolution", c.mesh_file ? json(nullptr) : json(c.resolution)},
            {"irregular", c.irregular},
            {"mesh_file", c.mesh_file ? json(c.positional) : json(nullptr)},
            {"vertices", r.vertices},
            {"faces", r.faces},
            {"mean_edge_length", r.mean_edge_length},
            {"samples", c.samples},
            {"mass", o.mass},
            {"spin_momentum", o.spin_momentum},
            {"time", o.time},
            {"start", {{"position", to_json(r.start_position)}, {"velocity", to_json(r.start_velocity)}}},
            {"exact_total_flux", r.exact_total_flux},
            {"smooth_steps", r.smooth_steps},
            {"folded_faces", r.folded_faces},
            {"fields", json::array()}};
  for (const FieldComparison& f : r.fields)
    j["fields"].push_back(
        {{"field", to_string(f.kind)},
         {"force", {{"max", f.force_max}, {"l2", f.force_l2}}},
         {"flux", {{"max", f.flux_max}, {"density_max", f.flux_density_max}, {"density_l2", f.flux_density_l2}}},
         {"trajectory",
          {{"end_time", f.end_time},
           {"stop_reason", f.stop_reason},
           {"crossings", f.crossings},
           {"vertex_events", f.vertex_events},
           {"distance_at_end", f.distance_at_end},
           {"max_distance", f.max_distance},
           {"integrated_turning_mesh", f.holonomy_mesh},
           {"integrated_turning_smooth", f.holonomy_smooth},
           {"integrated_turning", f.holonomy_difference},
           {"spin_direction_error", f.spin_direction_error},
           // The old names of the integrated turning, kept for one release (docs/model.md section 8).
           {"holonomy_mesh", f.holonomy_mesh},
           {"holonomy_smooth", f.holonomy_smooth},
           {"holonomy_difference", f.holonomy_difference}}}});
  return j.dump();
}

std::string converge_json(const ConvergeResult& r, const ConvergeOptions& o, const ConvergeContext& c) {
  json levels = json::array();
  for (std::size_t k = 0; k < r.levels.size(); ++k) {
    const ConvergeLevel& L = r.levels[k];
    json errs = json::object(), orders = json::object();
    for (std::size_t s = 0; s < r.series.size(); ++s) {
      errs[r.series[s].name] = L.errors[s];
      orders[r.series[s].name] = k > 0 ? number_or_null(r.series[s].observed_orders[k - 1]) : nullptr;
    }
    levels.push_back({{"level", k},
                      {"resolution", L.resolution},
                      {"h", L.h},
                      {"faces", L.faces},
                      {"error", L.errors[0]},
                      {"observed_order", orders[r.series[0].name]},
                      {"errors", errs},
                      {"observed_orders", orders}});
    if (!L.max_distances.empty()) {
      json md = json::object();
      for (std::size_t s = 0; s < r.series.size(); ++s) md[r.series[s].name] = L.max_distances[s];
      levels.back()["max_distance"] = L.max_distances[0];
      levels.back()["max_distances"] = md;
    }
  }
  json models = json::array();
  for (const ConvergeSeries& s : r.series) {
    json po = json::array();
    for (double p : s.observed_orders) po.push_back(number_or_null(p));
    models.push_back({{"field", s.name}, {"observed_order", number_or_null(s.fitted_order)}, {"observed_orders", po}});
    if (r.quantity == ConvergeQuantity::trajectory)
      models.back()["max_distance_observed_order"] = number_or_null(s.max_distance_fitted_order);
  }
  const json j = {{"surface", r.surface},
                  {"quantity", to_string(r.quantity)},
                  {"irregular", r.irregular},
                  {"mesh_file", c.mesh_file ? json(c.positional) : json(nullptr)},
                  {"geometry", c.geometry},
                  {"seed", c.seed},
                  {"time", r.time},
                  {"mass", o.mass},
                  {"spin_momentum", o.spin_momentum},
                  {"start", o.explicit_start ? json{{"position", {o.position.x, o.position.y, o.position.z}},
                                                    {"velocity", {o.velocity.x, o.velocity.y, o.velocity.z}}}
                                             : json{{"default", true}, {"speed", o.speed}}},
                  {"levels", levels},
                  {"observed_order", number_or_null(r.series[0].fitted_order)},
                  {"models", models}};
  return j.dump();
}

namespace {
json summary_json(const TopMotionSummary& s) {
  return {{"theta_min", number_or_null(s.theta_min)},
          {"theta_max", number_or_null(s.theta_max)},
          {"nutation_period", number_or_null(s.nutation_period)},
          {"mean_precession_rate", number_or_null(s.mean_precession_rate)}};
}
}  // namespace

std::string top_json(const TopStudyResult& r, const TopStudyOptions& o, const TopContext& c) {
  json mesh = summary_json(r.mesh);
  mesh["final_position"] = to_json(r.mesh_final_position);
  mesh["faces"] = r.faces;
  mesh["crossings"] = r.crossings;
  mesh["vertex_events"] = r.vertex_events;
  mesh["max_relative_energy_error"] = r.max_relative_energy_error;
  mesh["field"] = o.smooth_geometry ? "reconstruction" : c.field;
  mesh["geometry"] = c.geometry;
  if (o.smooth_geometry) mesh["steps"] = r.smooth_steps;
  mesh["resolution"] = c.resolution;
  const json j = {
      {"mesh", mesh},
      {"rigid_body", summary_json(r.rigid_body)},
      {"quadrature", summary_json(r.quadrature.summary)},
      {"disk",
       {{"radius", r.disk.radius},
        {"mass", r.disk.mass},
        {"spin_momentum", r.disk.spin_momentum},
        {"start_speed_offset", r.start_speed_offset}}},
      {"sample_dt", r.sample_dt},
      {"time", c.time},
  };
  return j.dump();
}

}  // namespace gg::report
