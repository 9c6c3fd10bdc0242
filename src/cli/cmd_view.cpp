// gyrogauss view MESH [--color K|none] [--method defect|jet] [--jet-degree D ...]
//     [--path PATH.csv ...] [--simulate "SIMULATE OPTIONS" ...] [--title TEXT] -o VIEW.html
// One self-contained HTML page (docs/view.md): the mesh coloured by K, the paths, the
// spinning disk on the first path, offline from file://.
//
// --simulate takes the options of `simulate` (without MESH and -o) as one argument,
// e.g. --simulate "--position 3,0,0 --velocity 0,1,0.5 --mass 1 --spin-momentum 1 --time 20";
// view runs this same program's simulate on MESH with them (so every check and message of
// simulate applies, and its exit code 1 or 2 is view's) into a temporary CSV, and draws
// that path first, before the --path files. Repeatable.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/common.h"
#include "cli/plot.h"
#include "core/error.h"
#include "view/path_csv.h"
#include "view/view_page.h"

namespace gg::cli {
namespace {

struct ViewArgs {
  MeshArgs mesh;
  std::string color = "K", method = "defect", output, title;
  JetArgs jet;
  std::vector<std::string> paths, simulate;
  std::size_t max_path_samples = 200000;
};

// Whitespace-separated words; '...' or "..." group a word with spaces.
std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  bool have = false;
  char quote = 0;
  for (char c : s) {
    if (quote) {
      if (c == quote) quote = 0;
      else cur += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      have = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (have) out.push_back(cur), cur.clear(), have = false;
    } else {
      cur += c;
      have = true;
    }
  }
  if (quote) throw UsageError("--simulate \"" + s + "\": unbalanced quote");
  if (have) out.push_back(cur);
  return out;
}

// Runs `gyrogauss simulate MESH <words> -o CSV` (this program), returns the path.
std::vector<PathSample> run_simulate_child(const ViewArgs& a, const std::string& options, std::uint64_t faces,
                                           int k) {
  const std::vector<std::string> words = split_words(options);
  for (const std::string& w : words)
    if (w == "-o" || w.rfind("--output", 0) == 0 || w.rfind("-o", 0) == 0 || w.rfind("--html", 0) == 0 ||
        w == "--json" || w == "--help" || w == "-h")
      throw UsageError("--simulate \"" + options + "\": " + w + " is not for --simulate (view writes the path itself)");
  char tmpl[] = "/tmp/gyrogauss-view-XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd < 0) throw InputError("--simulate: cannot create a temporary file in /tmp");
  ::close(fd);
  const std::string csv = std::string(tmpl) + ".csv";
  std::filesystem::rename(tmpl, csv);
  struct Remove {
    std::string p;
    ~Remove() { std::error_code ec; std::filesystem::remove(p, ec); }
  } remove{csv};
  std::vector<std::string> argv = {"/proc/self/exe", "simulate", a.mesh.path};
  if (a.mesh.repair) argv.push_back("--repair");
  if (a.mesh.weld_tolerance != 0) argv.push_back("--weld-tolerance=" + std::to_string(a.mesh.weld_tolerance));
  argv.insert(argv.end(), words.begin(), words.end());
  argv.push_back("-o");
  argv.push_back(csv);
  std::cerr << "view: simulate " << options << "\n";
  const int rc = run_python(argv);  // runs argv[0] without a shell, its stdout to our stderr
  if (rc == 2) throw UsageError("--simulate \"" + options + "\": simulate refused these options (see above)");
  if (rc != 0) throw InputError("--simulate \"" + options + "\": simulate failed (exit " + std::to_string(rc) + ")");
  (void)k;
  return read_path_csv(csv, faces);
}

int run_view(const ViewArgs& a) {
  // Usage first (exit 2), then what can be checked before the work (exit 1).
  view::ViewOptions o;
  if (a.color == "K") o.color = view::ViewColor::curvature;
  else if (a.color == "none") o.color = view::ViewColor::none;
  else throw UsageError("unknown --color '" + a.color + "' (expected K or none)");
  if (a.method != "defect" && a.method != "jet")
    throw UsageError("unknown --method '" + a.method + "' (expected defect or jet)");
  o.jet_method = a.method == "jet";
  o.jets = parse_jet_args(a.jet);
  if (a.max_path_samples < 2) throw UsageError("--max-path-samples must be at least 2");
  o.max_path_samples = a.max_path_samples;
  std::string ext = std::filesystem::path(a.output).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".html" && ext != ".htm") throw UsageError("-o " + a.output + ": expected a .html file");
  for (const std::string& s : a.simulate) split_words(s);
  check_output_path(a.output, "-o");
  view::require_three();

  StageLine stage;  // on a terminal: what a big mesh is waiting for, erased before the report
  const LoadedMesh m = load_mesh_args(a.mesh, &stage);
  std::vector<view::ViewPath> paths;
  for (std::size_t k = 0; k < a.simulate.size(); ++k)
    paths.push_back({"simulate " + a.simulate[k], run_simulate_child(a, a.simulate[k], m.mesh.num_faces(), int(k))});
  for (const std::string& p : a.paths) paths.push_back({p, read_path_csv(p, m.mesh.num_faces())});
  o.title = a.title.empty() ? std::filesystem::path(a.mesh.path).filename().string() : a.title;
  stage.show("writing " + a.output + "...");
  const std::size_t bytes = view::write_view_page(a.output, m.mesh, paths, o);
  stage.clear();
  std::printf("wrote %s (%.1f MB: %u faces, %zu path(s)); open it in a browser (offline, file://)\n",
              a.output.c_str(), double(bytes) / 1e6, unsigned(m.mesh.num_faces()), paths.size());
  return 0;
}

void add_view(CLI::App& app, Runner& run) {
  auto a = std::make_shared<ViewArgs>();
  auto* sub = app.add_subcommand(
      "view",
      "Write a self-contained 3D page (docs/view.md): the mesh coloured by K, paths of the disk, the spinning disk "
      "animated on the first path; opens offline in a browser");
  add_mesh_args(sub, a->mesh);
  sub->add_option("--color", a->color, "K (default): a diverging map of K with a legend; none: grey");
  sub->add_option("--method", a->method, "K from: defect (default, angle defect / vertex area) or jet (vertex jets)");
  add_jet_options(sub, a->jet);
  sub->add_option("--path", a->paths,
                  "Path CSVs of simulate -o (t,x,y,z,face,...) on this mesh: --path A.csv B.csv, or --path repeated");
  sub->add_option("--simulate", a->simulate,
                  "Run simulate on MESH with these options, given as one quoted argument (e.g. --simulate \"--position "
                  "3,0,0 --velocity 0,1,0 --mass 1 --spin-momentum 1 --time 20\"), and draw its path first; repeatable")
      ->allow_extra_args(false);
  sub->add_option("--title", a->title, "Title shown on the page (default: the mesh's file name)");
  sub->add_option("--max-path-samples", a->max_path_samples,
                  "Longer paths are thinned to about this many samples on the page (default 200000)");
  sub->add_option("-o,--output", a->output, "The page, VIEW.html")->required();
  sub->callback([a, &run] {
    run = [a] { return run_view(*a); };
  });
}

}  // namespace
GG_REGISTER_COMMAND(90, add_view);
}  // namespace gg::cli
