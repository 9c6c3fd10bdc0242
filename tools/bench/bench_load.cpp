// Load benchmark (issues 2 and 16): a 1.3M-face icosphere written as binary STL, OBJ and
// binary PLY; for each, gyrogauss's whole load (import + weld + validate + connectivity)
// beside assimp's read of the same file (ReadFile with no post-processing, and with
// Triangulate | ValidateDataStructure as issue 16 measures), in the same run, and the
// ratios. Phases are timed apart to show where the time goes (phase_import_welding: the
// import the load uses, a binary STL welded while read; phase_import + phase_weld: the
// unwelded import and the weld of its soup). Whole processes: import_vs_assimp.sh.
//   bench_load [--level N] [google-benchmark flags]
#include <benchmark/benchmark.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "io/export.h"
#include "io/import.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/load.h"
#include "mesh/validate.h"
#include "mesh/weld.h"
#include "surfaces/surface.h"

namespace {

namespace fs = std::filesystem;
int g_level = 8;  // 20 * 4^8 = 1,310,720 faces
fs::path g_dir;

void write_binary_stl(const fs::path& path, const gg::TriangleSoup& s) {
  std::ofstream out(path, std::ios::binary);
  char header[80] = {};
  std::memcpy(header, "gyrogauss benchmark sphere", 26);
  out.write(header, 80);
  const std::uint32_t n = std::uint32_t(s.triangles.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : s.triangles) {
    float rec[12] = {};
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) rec[3 + 3 * c + k] = float(s.positions[t[c]][k]);
    out.write(reinterpret_cast<const char*>(rec), 48);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

const std::map<std::string, fs::path>& files() {
  static std::map<std::string, fs::path> f = [] {
    g_dir = fs::temp_directory_path() / "gyrogauss-bench-load";
    fs::create_directories(g_dir);
    gg::GenerateOptions opt;
    opt.resolution = g_level;
    const gg::TriangleSoup soup = gg::generate_mesh(*gg::parse_surface("sphere:R=1"), opt);
    std::map<std::string, fs::path> m{{"stl", g_dir / "sphere.stl"}, {"obj", g_dir / "sphere.obj"},
                                      {"ply", g_dir / "sphere.ply"}};
    write_binary_stl(m["stl"], soup);
    gg::write_mesh(m["obj"], soup);
    gg::write_mesh(m["ply"], soup);
    std::fprintf(stderr, "bench_load: %zu faces, files in %s\n", soup.triangles.size(), g_dir.c_str());
    return m;
  }();
  return f;
}

void BM_AssimpPlainRead(benchmark::State& state, std::string fmt) {
  const fs::path p = files().at(fmt);
  for (auto _ : state) {
    Assimp::Importer imp;
    const aiScene* scene = imp.ReadFile(p.string(), 0);
    if (!scene) state.SkipWithError("assimp could not read the file");
    benchmark::DoNotOptimize(scene);
  }
}

void BM_AssimpValidatedRead(benchmark::State& state, std::string fmt) {
  const fs::path p = files().at(fmt);
  for (auto _ : state) {
    Assimp::Importer imp;
    const aiScene* scene = imp.ReadFile(p.string(), aiProcess_Triangulate | aiProcess_ValidateDataStructure);
    if (!scene) state.SkipWithError("assimp could not read the file");
    benchmark::DoNotOptimize(scene);
  }
}

void BM_GyrogaussLoad(benchmark::State& state, std::string fmt) {
  const fs::path p = files().at(fmt);
  for (auto _ : state) {
    gg::LoadedMesh m = gg::load_mesh(p);
    benchmark::DoNotOptimize(m.mesh.num_faces());
  }
}

// The phases of the load, each on its own.
void BM_PhaseImportWelding(benchmark::State& state, std::string fmt) {
  const fs::path p = files().at(fmt);
  for (auto _ : state) {
    std::size_t read = 0;
    benchmark::DoNotOptimize(gg::import_mesh_welding(p, read).soup.positions.size());
  }
}
void BM_PhaseImport(benchmark::State& state, std::string fmt) {
  const fs::path p = files().at(fmt);
  for (auto _ : state) benchmark::DoNotOptimize(gg::import_mesh(p).soup.triangles.size());
}
void BM_PhaseWeld(benchmark::State& state, std::string fmt) {
  const gg::TriangleSoup raw = gg::import_mesh(files().at(fmt)).soup;
  for (auto _ : state) {
    state.PauseTiming();
    gg::TriangleSoup s = raw;
    state.ResumeTiming();
    benchmark::DoNotOptimize(gg::weld_vertices(s).vertices_after);
  }
}
void BM_PhaseValidate(benchmark::State& state) {
  gg::TriangleSoup s = gg::import_mesh(files().at("stl")).soup;
  gg::weld_vertices(s);
  for (auto _ : state) benchmark::DoNotOptimize(gg::validate(s).findings.size());
}
void BM_PhaseConnectivity(benchmark::State& state) {
  gg::TriangleSoup s = gg::import_mesh(files().at("stl")).soup;
  gg::weld_vertices(s);
  for (auto _ : state) benchmark::DoNotOptimize(gg::HalfedgeMesh::build(s).num_halfedges());
}

// "gyrogauss_load/stl/real_time" -> "gyrogauss_load/stl".
std::string base_name(const std::string& name) {
  const auto cut = name.find("/real_time");
  return cut == std::string::npos ? name : name.substr(0, cut);
}

// Collects mean times so that the ratios can be printed after the run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> seconds;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs)
      if (r.run_type == Run::RT_Iteration && r.iterations > 0)
        seconds[base_name(r.benchmark_name())] =
            r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--level") {
      g_level = std::atoi(argv[i + 1]);
      for (int j = i; j + 2 < argc + 1; ++j) argv[j] = argv[j + 2];
      argc -= 2;
      break;
    }
  for (const char* fmt : {"stl", "obj", "ply"}) {
    benchmark::RegisterBenchmark((std::string("assimp_plain_read/") + fmt).c_str(), BM_AssimpPlainRead, fmt)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark((std::string("assimp_validated_read/") + fmt).c_str(), BM_AssimpValidatedRead, fmt)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark((std::string("gyrogauss_load/") + fmt).c_str(), BM_GyrogaussLoad, fmt)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark((std::string("phase_import_welding/") + fmt).c_str(), BM_PhaseImportWelding, fmt)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark((std::string("phase_import/") + fmt).c_str(), BM_PhaseImport, fmt)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark((std::string("phase_weld/") + fmt).c_str(), BM_PhaseWeld, fmt)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  benchmark::RegisterBenchmark("phase_validate/stl", BM_PhaseValidate)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("phase_connectivity/stl", BM_PhaseConnectivity)
      ->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::Initialize(&argc, argv);
  files();
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const char* baseline : {"assimp_plain_read", "assimp_validated_read"}) {
    std::printf("\nratio of gyrogauss load (import+weld+validate+connectivity) to %s:\n", baseline);
    for (const char* fmt : {"stl", "obj", "ply"}) {
      const auto a = reporter.seconds.find(std::string(baseline) + "/" + fmt);
      const auto g = reporter.seconds.find(std::string("gyrogauss_load/") + fmt);
      if (a != reporter.seconds.end() && g != reporter.seconds.end())
        std::printf("  %-4s assimp %8.1f ms   gyrogauss %8.1f ms   ratio %.2f\n", fmt, 1e3 * a->second,
                    1e3 * g->second, g->second / a->second);
    }
  }
  fs::remove_all(g_dir);
  return 0;
}
