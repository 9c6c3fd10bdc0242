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
// rows of the CLI's trajectory CSV). The CLI's own simulate keeps its streaming CSV and
// progress sink; tests/python checks that both give the same JSON.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/vec.h"
#include "mesh/load.h"
#include "reconstruction/jets.h"
#include "studies/compare.h"
#include "studies/converge.h"
#include "studies/top_study.h"

namespace gg::report {

// `gyrogauss info --json` of a loaded mesh (topology, checks, what loading did).
std::string info_json(const LoadedMesh& m);

// --- simulate --------------------------------------------------------------------------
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
};

// The path as the CLI's trajectory CSV has it, one entry per row: t,x,y,z,face,vx,vy,vz,psi,energy.
struct SimulatePath {
  std::vector<double> t;
  std::vector<Vec3> position;
  std::vector<Index> face;
  std::vector<Vec3> velocity;
  std::vector<double> psi, energy;
};

struct SimulateReport {
  std::string json;
  SimulatePath path;
};

// The checks of `gyrogauss simulate` that need no mesh: UsageError for contradictory
// options or unknown names, InputError for impossible values (same messages as the CLI).
void check_simulate_request(const SimulateRequest& request);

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
