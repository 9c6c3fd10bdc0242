// The reports of the commands as data: the JSON objects that `gyrogauss <command> --json`
// prints (CLI.md), built in one place so that the command line and the Python module
// (python/, docs/python.md) return exactly the same fields and numbers.
//
// Each function returns the JSON text (nlohmann's dump(), shortest round-trip doubles,
// keys sorted); the CLI parses it back and prints it indented, Python json.loads it. No
// third-party type appears here (README "Layout": the public headers stay free of them).
//
// simulate() is the whole mesh / smooth walk of `gyrogauss simulate` after the mesh is
// loaded, with the same checks and messages, and optionally the path as flat arrays (the
// rows of the CLI's trajectory CSV). The CLI runs its simulate through it too, streaming
// the rows to its CSV / VTK / PLY writer and progress line through a SimulateObserver.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/vec.h"
#include "dynamics/walk.h"
#include "mesh/load.h"
#include "reconstruction/jets.h"
#include "studies/compare.h"
#include "studies/converge.h"
#include "studies/top_study.h"

namespace gg::report {

// `gyrogauss info --json` of a loaded mesh (topology, checks, what loading did).
std::string info_json(const LoadedMesh& m);

// --geometry mesh|smooth of simulate, converge and top: true for smooth (the reconstructed
// surface), UsageError otherwise.
bool parse_geometry(const std::string& name);

// --- simulate --------------------------------------------------------------------------
// One row of the path (the CLI's trajectory CSV: t,x,y,z,face,vx,vy,vz,psi,energy).
struct SimulateRow {
  double t;
  Vec3 position;
  Index face;
  Vec3 velocity;
  double psi, energy;
};

// Receives the path while simulate() runs (the CLI writes its CSV and shows its progress
// from it); simulate() never stores these rows.
class SimulateObserver {
 public:
  virtual ~SimulateObserver() = default;
  // true: the smooth walk samples its path at T/1000 when no sample_dt is given.
  virtual bool wants_path() const = 0;
  // Before the first row. The mesh walk: after the start is found and the run's length
  // accepted, with its limits; the smooth walk: after the walk, with limits null.
  virtual void begin(const WalkLimits* limits) = 0;
  // Every row, in order; `kind` is the mesh walk's sample kind (SampleKind::interval for the
  // smooth walk's samples but its first and last, which are start and end).
  virtual void row(const SimulateRow& row, SampleKind kind) = 0;
  // false: row() does nothing with rows (no file, no progress), and the mesh walk does not
  // make them (their 3D position and velocity are two to four cache misses per crossing
  // on a big mesh: docs/performance.md, "Third pass"). Asked once, before begin().
  virtual bool wants_rows() const { return true; }
  // After the last row, before the report is built.
  virtual void end() = 0;
};

struct SimulateRequest {
  Vec3 position, velocity, gravity{};
  // How the caller wrote the position, for messages ("--position X,Y,Z is ... from ...").
  std::string position_text;
  double mass = std::numeric_limits<double>::quiet_NaN();
  double spin_momentum = std::numeric_limits<double>::quiet_NaN();
  double axial_inertia = 1.0;
  std::optional<double> time;
  std::optional<long long> crossings;
  std::optional<double> sample_dt;
  std::string field = "face", boundary = "stop", geometry = "mesh";
  std::string reference;  // analytic surface spec for field "exact" (empty: none)
  JetOptions jets;
  // Record the path (start, every crossing, every sample, end; for the smooth walk the
  // samples at sample_dt, T/1000 by default). false: only the JSON.
  bool keep_path = false;
  SimulateObserver* observer = nullptr;  // not owned; may be null
};

// The path as the CLI's trajectory CSV has it, one entry per row: t,x,y,z,face,vx,vy,vz,psi,energy.
struct SimulatePath {
  std::vector<double> t;
  std::vector<Vec3> position;
  std::vector<Index> face;
  std::vector<Vec3> velocity;
  std::vector<double> psi, energy;
};

// The report's numbers (the JSON is made of these; the CLI's text output prints some).
struct SimulateSummary {
  bool smooth = false;  // --geometry smooth
  std::string stop_reason, field, boundary;
  double t = 0;  // the end
  Vec3 position, velocity;
  Index face = kInvalidIndex;
  double psi = 0, holonomy = 0;
  Index start_face = kInvalidIndex;
  Vec3 start_position, start_velocity;
  double distance_to_mesh = 0, speed_initial = 0, speed_final = 0;
  unsigned long long crossings = 0, vertex_events = 0, boundary_events = 0;
  double energy_initial = 0, energy_final = 0, max_relative_energy_error = 0;
  // The smooth walk's: integrator steps, jet degree, jets that fell back to a lower degree.
  long long steps = 0, jet_fallbacks = 0;
  int jet_degree = 0;
};

struct SimulateReport {
  std::string json;
  SimulateSummary summary;
  SimulatePath path;
};

// The checks of `gyrogauss simulate` that need no mesh: UsageError for contradictory
// options or unknown names, InputError for impossible values (same messages as the CLI).
// check_simulate_request is the three stages in a row; a caller that parses its own text
// between them (the CLI reads --position, --velocity and --gravity after the first and
// its jet options after the second) calls them one by one, so that the first of several
// problems is named in the same order everywhere.
void check_simulate_request(const SimulateRequest& request);
void check_simulate_run_length(const SimulateRequest& request);  // exactly one of time, crossings
void check_simulate_names(const SimulateRequest& request);       // vectors finite, field, boundary, geometry
void check_simulate_values(const SimulateRequest& request);      // reference, combinations, values

// check_simulate_request, then the walk on `mesh` (InputError for a start too far from the
// mesh, a run of impossible length, ...), and the report.
SimulateReport simulate(const HalfedgeMesh& mesh, const SimulateRequest& request);

// --- compare, converge, top -------------------------------------------------------------
// What the JSON takes from the request besides the study's result.
struct CompareContext {
  std::string positional;  // the surface spec or the mesh file as given
  bool mesh_file = false;
  int resolution = 0;      // surface specs
  bool irregular = false;
  std::string samples = "centroids";
};
std::string compare_json(const CompareResult& result, const CompareOptions& options, const CompareContext& context);

struct ConvergeContext {
  std::string positional;
  bool mesh_file = false;
  std::string geometry = "mesh";
  unsigned long long seed = 1;
};
std::string converge_json(const ConvergeResult& result, const ConvergeOptions& options,
                          const ConvergeContext& context);

struct TopContext {
  std::string field = "face", geometry = "mesh";
  int resolution = 5;
  double time = 0;
};
std::string top_json(const TopStudyResult& result, const TopStudyOptions& options, const TopContext& context);

}  // namespace gg::report
