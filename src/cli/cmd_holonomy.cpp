// gyrogauss holonomy MESH (--vertex I | --loop FACES.txt) [--json]  (CLI.md; docs/model.md
// section 5): the transport rotation around the one-ring of a vertex or around a loop
// of faces, and the angle defect it encloses when the loop bounds a disk.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/common.h"
#include "core/error.h"
#include "geometry/face_frames.h"
#include "geometry/holonomy.h"
#include "geometry/transport.h"

namespace gg::cli {
namespace {

struct HolonomyArgs {
  MeshArgs mesh;
  std::string vertex;  // parsed by parse_vertex: CLI11 would saturate 10^20 to 2^63 - 1
  std::string loop_path;
  bool json = false;
};

// A loop file: whitespace-separated face indices, each adjacent to the next and the
// last to the first (a final repeat of the first face is accepted and dropped).
// A token of the file for a message: at most 40 characters, bytes outside printable
// ASCII as \xHH (a binary file must not put raw bytes on the terminal).
std::string printable(const std::string& token) {
  std::string s;
  for (std::size_t i = 0; i < token.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      s += char(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      s += buf;
    }
  }
  if (token.size() > 40) s += "...";
  return s;
}

std::vector<Index> read_loop_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such loop file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a loop file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the loop file");
  std::vector<Index> faces;
  std::string token;
  std::size_t position = 0;
  while (in >> token) {
    ++position;
    Index value = 0;
    const char* end = token.data() + token.size();
    const auto [ptr, err] = std::from_chars(token.data(), end, value);
    if (err == std::errc::result_out_of_range)
      throw InputError(path + ": face index '" + printable(token) + "' at position " + std::to_string(position) +
                       " is out of range");
    if (err != std::errc() || ptr != end)
      throw InputError(path + ": '" + printable(token) + "' at position " + std::to_string(position) +
                       " is not a face index (expected a non-negative integer)");
    faces.push_back(value);
  }
  if (in.bad()) throw InputError(path + ": read error");
  if (faces.empty()) throw InputError(path + ": the loop file lists no faces");
  if (faces.size() > 3 && faces.back() == faces.front()) faces.pop_back();
  if (faces.size() < 3)
    throw InputError(path + ": a loop needs at least 3 faces, the file lists " + std::to_string(faces.size()));
  return faces;
}

// --vertex I: a whole decimal integer (else a usage error, before the mesh is read); -1
// stands for one too large for long long, refused as out of range like any negative one.
long long parse_vertex(const std::string& text) {
  long long v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, err] = std::from_chars(text.data(), end, v);
  if (text.empty() || ptr != end || (err != std::errc() && err != std::errc::result_out_of_range))
    throw UsageError("--vertex expects a vertex index (an integer), got '" + printable(text) + "'");
  return err == std::errc::result_out_of_range ? -1 : v;
}

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

void add_holonomy(CLI::App& app, Runner& run) {
  auto args = std::make_shared<HolonomyArgs>();
  auto* sub = app.add_subcommand(
      "holonomy",
      "Holonomy of the discrete Levi-Civita connection (docs/model.md section 5) around the one-ring of a "
      "vertex or around a closed loop of faces; for a loop bounding a disk (the side left of travel), "
      "also the enclosed angle defect");
  add_mesh_args(sub, args->mesh);
  auto* vopt = sub->add_option("--vertex", args->vertex,
                               "Interior vertex: loop over its faces counter-clockwise (holonomy = its angle "
                               "defect mod 2 pi)");
  auto* lopt = sub->add_option("--loop", args->loop_path,
                               "File of whitespace-separated face indices, each sharing an edge with the next "
                               "and the last with the first");
  vopt->excludes(lopt);
  lopt->excludes(vopt);
  sub->add_flag("--json", args->json, "One JSON object on stdout");
  sub->callback([args, &run, vopt, lopt] {
    if (vopt->count() == 0 && lopt->count() == 0) throw CLI::RequiredError("--vertex or --loop");
    const bool by_vertex = vopt->count() > 0;
    run = [args, by_vertex] {
      // Read the loop before the mesh: a bad loop file is reported without waiting.
      std::vector<Index> loop;
      if (!by_vertex) loop = read_loop_file(args->loop_path);
      const long long vertex = by_vertex ? parse_vertex(args->vertex) : -1;
      StageLine stage;  // on a terminal: what a big mesh is waiting for, erased before the report
      const LoadedMesh m = load_mesh_args(args->mesh, &stage);
      const HalfedgeMesh& mesh = m.mesh;
      if (by_vertex && (vertex < 0 || vertex >= (long long)mesh.num_vertices()))
        throw InputError("--vertex " + args->vertex + " is out of range (the mesh has " +
                         std::to_string(mesh.num_vertices()) + " vertices)");
      stage.show("building the frames and transport maps of " + std::to_string(mesh.num_faces()) + " faces...");
      const FaceFrames frames = FaceFrames::build(mesh);
      const FaceTransport transport = FaceTransport::build(mesh, frames);
      stage.clear();
      LoopHolonomy h;
      try {
        h = by_vertex ? vertex_ring_holonomy(mesh, frames, transport, Index(vertex))
                      : loop_holonomy(mesh, frames, transport, loop);
      } catch (const InputError& e) {
        throw InputError((by_vertex ? std::string("--vertex: ") : args->loop_path + ": ") + e.what());
      }
      if (args->json) {
        nlohmann::json j = {
            {"holonomy", h.holonomy},
            {"enclosed_angle_defect", number_or_null(h.enclosed_angle_defect)},
            {"unwrapped_holonomy", number_or_null(h.unwrapped)},
            {"total_turning", number_or_null(h.total_turning)},
            {"encloses_disk", h.encloses_disk},
            {"enclosed_vertices", h.enclosed_vertices.size()},
            {"faces", h.faces},
        };
        if (by_vertex) j["vertex"] = vertex;
        if (!h.encloses_disk) j["region_note"] = h.region_note;
        print_json(j);
      } else {
        char buf[160];
        if (by_vertex)
          std::cout << "one-ring of vertex " << vertex << " (" << h.faces.size() << " faces)\n";
        else
          std::cout << "loop of " << h.faces.size() << " faces from " << args->loop_path << "\n";
        std::snprintf(buf, sizeof buf, "  holonomy               %.15g rad (mod 2 pi, in (-pi, pi])\n", h.holonomy);
        std::cout << buf;
        if (h.encloses_disk) {
          std::snprintf(buf, sizeof buf, "  enclosed angle defect  %.15g rad over %zu vertices (left of travel)\n",
                        h.enclosed_angle_defect, h.enclosed_vertices.size());
          std::cout << buf;
          std::snprintf(buf, sizeof buf, "  unwrapped holonomy     %.15g rad\n", h.unwrapped);
          std::cout << buf;
        } else {
          std::cout << "  enclosed angle defect  none: " << h.region_note << "\n";
        }
      }
      return 0;
    };
  });
}

}  // namespace
GG_REGISTER_COMMAND(40, add_holonomy);
}  // namespace gg::cli
