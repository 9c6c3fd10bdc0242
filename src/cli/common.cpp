#include "cli/common.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "core/error.h"
#include "studies/compare.h"

namespace gg::cli {

void add_mesh_args(CLI::App* sub, MeshArgs& args) {
  sub->add_option("MESH", args.path, "Triangle mesh file (OBJ, STL, PLY, OFF, glTF/GLB)")->required();
  sub->add_flag("--repair", args.repair,
                "Repair a broken mesh (drop degenerate, duplicate and unreferenced elements, split "
                "non-manifold edges and vertices, orient consistently and outward) instead of refusing it");
  sub->add_option("--weld-tolerance", args.weld_tolerance,
                  "Merge vertices closer than EPS (default 0: only bit-identical positions)")
      ->check(CLI::Validator(
          [](std::string& text) {
            // Not CLI::NonNegativeNumber: its message prints the range up to 1.8e308 in full.
            char* end = nullptr;
            const double x = std::strtod(text.c_str(), &end);
            const bool ok = !text.empty() && end == text.c_str() + text.size() && std::isfinite(x) && x >= 0;
            return ok ? std::string() : "--weld-tolerance must be a finite number >= 0, got '" + text + "'";
          },
          "", "EPS >= 0"));
}

StageLine::StageLine() : on_(isatty(STDERR_FILENO) != 0) {}

void StageLine::show(const std::string& text) {
  if (!on_) return;
  std::fprintf(stderr, "\r%s\033[K", text.c_str());  // \033[K: erase the rest of the line
  std::fflush(stderr);
  shown_ = true;
}

void StageLine::clear() {
  if (!shown_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_ = false;
}

LoadedMesh load_mesh_args(const MeshArgs& args, StageLine* stage) {
  LoadOptions opt;
  opt.repair = args.repair;
  opt.weld_tolerance = args.weld_tolerance;
  if (stage != nullptr) stage->show("reading " + args.path + "...");
  LoadedMesh m = load_mesh(args.path, opt);
  if (stage != nullptr) stage->clear();
  for (const auto& w : m.report.warnings) std::cerr << "warning: " << args.path << ": " << w << "\n";
  for (const auto& c : m.report.repair.changes) std::cerr << "repair: " << args.path << ": " << c << "\n";
  return m;
}

// Exactly three comma-separated parts, each one whole number (surrounding blanks allowed):
// "1,2", "1,2,3,4", "1,,3" and "1,2,3," (an empty fourth part) are all refused, as is
// anything std::stod does not read entirely ("1x") and NaN or infinity.
Vec3 parse_vec3(const std::string& text, const std::string& option) {
  const auto malformed = [&] {
    return UsageError(option + " expects X,Y,Z (three numbers), got '" + text + "'");
  };
  Vec3 v;
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t comma = text.find(',', start);
    if ((k < 2) != (comma != std::string::npos)) throw malformed();
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(part, &used);
    } catch (const std::out_of_range&) {
      throw UsageError(option + " has a component outside the range of double precision in '" + text + "'");
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0) throw malformed();
    while (used < part.size() && std::isspace(static_cast<unsigned char>(part[used]))) ++used;
    if (used != part.size()) throw malformed();
    if (!std::isfinite(x)) throw UsageError(option + " has a non-finite component in '" + text + "'");
    v[k] = x;
    start = comma + 1;
  }
  return v;
}

bool parse_explicit_start(const std::string& position_text, const std::string& velocity_text, bool speed_given,
                          Vec3& position, Vec3& velocity) {
  if (!explicit_start_given(!position_text.empty(), !velocity_text.empty(), speed_given)) return false;
  position = parse_vec3(position_text, "--position");
  velocity = parse_vec3(velocity_text, "--velocity");
  check_start_velocity(velocity);
  return true;
}

CLI::Option* add_seed_option(CLI::App* sub, unsigned long long& seed, const std::string& help) {
  // CLI11 would read "-1" into an unsigned integer as 2^64 - 1: digits only.
  return sub->add_option("--seed", seed, help)
      ->check(CLI::Validator(
          [](std::string& text) {
            const bool digits = !text.empty() && text.size() <= 19 &&
                                text.find_first_not_of("0123456789") == std::string::npos;
            return digits ? std::string()
                          : "--seed must be a non-negative integer below 10^19, got '" + text + "'";
          },
          "", "non-negative integer"));
}

void check_output_path(const std::string& path, const std::string& option) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) throw InputError(option + " " + path + ": is a directory, not a file");
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::exists(dir, ec))
    throw InputError(option + " " + path + ": cannot write: the directory " + dir.string() + " does not exist");
  if (!fs::is_directory(dir, ec))
    throw InputError(option + " " + path + ": cannot write: " + dir.string() + " is not a directory");
  if (::access(dir.c_str(), W_OK) != 0)
    throw InputError(option + " " + path + ": cannot write: the directory " + dir.string() + " is not writable");
}

bool names_mesh_file(const std::string& positional) {
  std::error_code ec;
  return std::filesystem::is_regular_file(positional, ec);
}

void add_jet_options(CLI::App* sub, JetArgs& args) {
  sub->add_option("--jet-degree", args.degree,
                  "Degree of the vertex jets of the reconstruction: 2, 3 or 4 (default; docs/model.md, \"The "
                  "reconstructed surface\")");
  sub->add_option("--jet-rings", args.rings,
                  "Smallest ring neighbourhood of a jet fit, 1 (default) to 6; larger smooths a noisy scan");
  sub->add_option("--jet-fitter", args.fitter,
                  "own (default: QR in the vertex-normal frame) or cgal (CGAL's Monge_via_jet_fitting: ten "
                  "times slower over a mesh)");
}

JetOptions parse_jet_args(const JetArgs& args) {
  JetOptions o;
  o.degree = parse_jet_degree(args.degree);
  if (args.rings < 1 || args.rings > kMaxJetRings)
    throw UsageError("--jet-rings must be in 1.." + std::to_string(kMaxJetRings) + ", not " + std::to_string(args.rings));
  o.min_rings = args.rings;
  o.fitter = parse_jet_fitter(args.fitter);
  return o;
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

}  // namespace gg::cli
