// Pieces every subcommand shares: the MESH argument with --repair / --weld-tolerance,
// vector arguments "X,Y,Z", JSON on stdout.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "core/vec.h"
#include "geometry/field_model.h"
#include "mesh/load.h"
#include "reconstruction/jets.h"

namespace gg::cli {

struct MeshArgs {
  std::string path;
  bool repair = false;
  double weld_tolerance = 0.0;
};

// Adds the positional MESH and the --repair and --weld-tolerance options.
void add_mesh_args(CLI::App* sub, MeshArgs& args);

// On a terminal (stderr), one transient line naming the stage of a long set-up (reading a
// big mesh takes seconds): show() writes it over the line before, clear() erases it, and so
// does the destructor, so that what follows on stderr (a warning, a progress line, the
// error message of a throw) starts on a clean line. Off a terminal it writes nothing.
class StageLine {
 public:
  StageLine();  // on if stderr is a terminal
  StageLine(const StageLine&) = delete;
  StageLine& operator=(const StageLine&) = delete;
  ~StageLine() { clear(); }
  void show(const std::string& text);
  void clear();
  bool on() const { return on_; }  // stderr is a terminal

 private:
  bool on_, shown_ = false;
};

// Loads through gg::load_mesh; prints warnings and what repair changed to stderr. With a
// stage line: "reading PATH..." on it while the file is read and checked, erased before
// the warnings.
LoadedMesh load_mesh_args(const MeshArgs& args, StageLine* stage = nullptr);

// "X,Y,Z" -> Vec3; throws UsageError naming the option on anything else (NaN included).
Vec3 parse_vec3(const std::string& text, const std::string& option);

// The disk's start of compare and converge: --position and --velocity together (true:
// an explicit start, parsed into position / velocity), or neither (false: the default
// start at --speed). UsageError for one without the other or with --speed given;
// InputError for a zero velocity.
bool parse_explicit_start(const std::string& position_text, const std::string& velocity_text, bool speed_given,
                          Vec3& position, Vec3& velocity);

// --seed S: a non-negative integer (digits only, below 10^19; "-1" is refused rather than
// wrapped to 2^64 - 1 as CLI11 would).
CLI::Option* add_seed_option(CLI::App* sub, unsigned long long& seed, const std::string& help);

// An output file the command will write at the end: fail before the work (exit 1) if it
// cannot be created there: its directory does not exist or is not writable, or the path
// is a directory. Empty path: nothing to check. Does not create the file.
void check_output_path(const std::string& path, const std::string& option);

// compare / converge: a positional that names an existing file is a mesh (CLI contract).
bool names_mesh_file(const std::string& positional);


// --jet-degree D, --jet-rings K and --jet-fitter own|cgal of the commands that fit jets (docs/model.md, "The
// reconstructed surface"), and their parsing (UsageError for values out of range).
struct JetArgs {
  std::string degree = "4", fitter = "own";
  int rings = 1;
};
void add_jet_options(CLI::App* sub, JetArgs& args);
JetOptions parse_jet_args(const JetArgs& args);

// One JSON object on stdout, nothing else (CLI.md).
void print_json(const nlohmann::json& j);

}  // namespace gg::cli
