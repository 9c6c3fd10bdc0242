// Every third-party mesh in ../shared/meshes through `gyrogauss info`: the clean ones
// load and match the README table there (V, F, chi, boundary edges, after exact
// welding); the broken ones are refused naming their defect, and become valid with
// --repair.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_support.h"

namespace gg {
namespace {

struct Expected {
  const char* file;
  // Accepted without --repair: V, F, chi (over referenced vertices), boundary edges,
  // components, as in ../shared/meshes/README.md (V after exact welding where the
  // README gives it).
  bool accepted;
  long V, F, chi, boundary_edges, components;
  const char* refusal;  // words of the refusal if not accepted
};

// From ../shared/meshes/README.md. For refused meshes V/F/chi are not checked here.
const Expected kTable[] = {
    {"spot.obj", true, 2930, 5856, 2, 0, 1, ""},
    {"bob_small.ply", true, 250, 500, 0, 0, 1, ""},
    {"fertility.off", true, 4494, 9000, -6, 0, 1, ""},
    {"torus.STL", true, 4350, 8700, 0, 0, 1, ""},
    {"1002_tray_bottom.STL", true, 2216, 4520, -44, 0, 1, ""},
    // Closed but inward-oriented (signed volume < 0, and its stored normals agree with
    // the winding): usable, so a warning; --repair flips it outward.
    {"horse.ply", true, 48485, 96966, 2, 0, 1, ""},
    {"armadillo.obj", true, 43243, 86482, 2, 0, 1, ""},
    {"igea.ply", true, 134345, 268686, 2, 0, 1, ""},
    // 1,113 unreferenced vertices: a warning; chi -3 over the referenced ones.
    {"bunny.ply", true, 35947, 69451, -3, 223, 1, ""},
    {"camelhead.off", true, 11381, 22704, 1, 56, 1, ""},
    {"soup.stl", true, 300, 100, 100, 300, 100, ""},
    {"cow.obj", false, 0, 0, 0, 0, 0, "1 non-manifold vertex"},
    {"beetle.obj", false, 0, 0, 0, 0, 0, "47 non-manifold edges"},
    {"bunny-trimesh.ply", false, 0, 0, 0, 0, 0, "non-manifold edges"},
    {"ogre.obj", false, 0, 0, 0, 0, 0, "4 zero-area faces"},
    // After exact welding (102 duplicated positions merged) the boxes meet in
    // non-manifold vertices.
    {"two-boxes-bad-self-union.ply", false, 0, 0, 0, 0, 0, "non-manifold vert"},
};

const Expected* expected_for(const std::string& name) {
  for (const auto& e : kTable)
    if (name == e.file) return &e;
  return nullptr;
}

TEST(CliSharedMeshes, EveryFileIsLoadedOrRefusedAsTheReadmeSays) {
  GG_REQUIRE_SHARED_MESHES();
  const auto files = test::shared_mesh_files();
  EXPECT_EQ(files.size(), std::size(kTable)) << "a mesh was added or removed in ../shared/meshes";
  for (const auto& path : files) {
    const std::string name = path.filename().string();
    SCOPED_TRACE(name);
    const Expected* e = expected_for(name);
    ASSERT_NE(e, nullptr) << "no expectation for " << name;
    const auto r = test::run_cli({"info", path.string(), "--json"});
    EXPECT_EQ(r.signal, 0);
    if (e->accepted) {
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const auto j = nlohmann::json::parse(r.out);
      EXPECT_EQ(j["vertices"].get<long>(), e->V);
      EXPECT_EQ(j["faces"].get<long>(), e->F);
      EXPECT_EQ(j["euler_characteristic"].get<long>(), e->chi);
      EXPECT_EQ(j["boundary_edges"].get<long>(), e->boundary_edges);
      EXPECT_EQ(j["components"].get<long>(), e->components);
      EXPECT_EQ(j["closed"].get<bool>(), e->boundary_edges == 0);
    } else {
      EXPECT_EQ(r.exit_code, 1) << r.err;
      EXPECT_NE(r.err.find(e->refusal), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("rerun with --repair"), std::string::npos) << r.err;
    }
  }
}

TEST(CliSharedMeshes, EveryRepairableFileBecomesValidWithRepair) {
  GG_REQUIRE_SHARED_MESHES();
  for (const auto& path : test::shared_mesh_files()) {
    const std::string name = path.filename().string();
    SCOPED_TRACE(name);
    const auto r = test::run_cli({"info", path.string(), "--repair", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["faces"].get<long>(), 0);
    const Expected* e = expected_for(name);
    ASSERT_NE(e, nullptr);
    if (!e->accepted) {
      EXPECT_FALSE(j["repairs"].empty()) << "a refused mesh was accepted by --repair without a change";
    } else if (name == "horse.ply") {
      EXPECT_EQ(j["repairs"].size(), 1u) << "horse only needs flipping outward: " << j["repairs"].dump();
      EXPECT_EQ(j["faces"].get<long>(), e->F);
    } else if (name != "bunny.ply") {
      // A clean mesh is left as it is (bunny loses its unreferenced vertices).
      EXPECT_TRUE(j["repairs"].empty()) << j["repairs"].dump();
      EXPECT_EQ(j["faces"].get<long>(), e->F);
    }
  }
}

}  // namespace
}  // namespace gg
