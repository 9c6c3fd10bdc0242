// gyrogauss generate SURFACE --resolution N [--irregular] [--seed S] -o OUT  (CLI.md):
// a mesh of an analytic surface (docs/model.md section 7), every vertex on the surface.
#include <iostream>
#include <memory>
#include <string>

#include "cli/command.h"
#include "cli/common.h"
#include "io/export.h"
#include "surfaces/surface.h"

namespace gg::cli {
namespace {

struct GenerateArgs {
  std::string surface;
  int resolution = 0;
  bool irregular = false;
  unsigned long long seed = 1;
  std::string output;
};

int run_generate(const GenerateArgs& args) {
  const std::unique_ptr<Surface> surface = parse_surface(args.surface);
  GenerateOptions options;
  options.resolution = args.resolution;
  options.irregular = args.irregular;
  options.seed = args.seed;
  check_output_path(args.output, "-o");  // before generating a mesh that may be large
  const TriangleSoup soup = generate_mesh(*surface, options);
  write_mesh(args.output, soup);
  std::cerr << surface->spec() << " resolution " << args.resolution
            << (args.irregular ? " irregular (seed " + std::to_string(args.seed) + ")" : " regular")
            << ": " << soup.positions.size() << " vertices, " << soup.triangles.size()
            << " faces -> " << args.output << "\n";
  return 0;
}

void add_generate(CLI::App& app, Runner& run) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* sub = app.add_subcommand(
      "generate",
      "Mesh an analytic surface with every vertex exactly on it: an icosphere for sphere and "
      "ellipsoid, a structured grid (rings for the cone) for the others; outward oriented on "
      "closed surfaces.");
  sub->add_option("SURFACE", args->surface,
                  "NAME[:key=value,...]: plane:size=1, sphere:R=1, ellipsoid:a=1,b=1.5,c=2, "
                  "torus:a=2,b=1, cylinder:r=1,h=2, cone:r=1,h=2, saddle:c=1,size=1, "
                  "catenoid:c=1,h=1 (NAME alone: these defaults)")
      ->required();
  sub->add_option("--resolution", args->resolution,
                  "icosphere subdivision level for sphere and ellipsoid (0..10, 20*4^N faces); "
                  "else segments along the longest parameter direction (3..4096)")
      ->required();
  sub->add_flag("--irregular", args->irregular,
                "jitter every vertex along the surface (seeded, reproducible; boundary vertices "
                "only along the boundary; no flipped faces, no angle below 15 degrees unless the "
                "regular mesh has one)");
  auto* seed = add_seed_option(sub, args->seed, "seed of the --irregular jitter (default 1)");
  sub->add_option("-o,--output", args->output, "output mesh: .obj, .ply or .vtk")->required();
  sub->callback([args, seed, &run] {
    if (seed->count() > 0 && !args->irregular)
      std::cerr << "warning: --seed has no effect without --irregular\n";
    run = [args] { return run_generate(*args); };
  });
}

}  // namespace

GG_REGISTER_COMMAND(20, add_generate);

}  // namespace gg::cli
