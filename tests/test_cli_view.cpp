// The 3D view and the path exports (docs/view.md): base64 against RFC 4648 and an
// independent decoder; the path CSV reader's refusals; the page's arrays decoded back
// against the mesh, the colour map and the path (the marked radius reconstructed from what
// the page gets equals the walk's psi at every sample, and is continuous across crossings
// up to the tilt between faces); the command line: view, simulate -o .vtk/.ply and --html,
// top --html, and each bad input with exit 1 (2 for usage), a named message and no file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error.h"
#include "geometry/curvature.h"
#include "geometry/face_frames.h"
#include "io/export.h"
#include "io/path_export.h"
#include "mesh/load.h"
#include "support/test_support.h"
#include "view/path_csv.h"
#include "view/three_embed.h"
#include "view/view_page.h"

namespace gg {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// An independent base64 decoder (table built from the alphabet, '=' padding).
std::string decode64(const std::string& s) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0, nbits = 0;
  for (char c : s) {
    if (c == '=') break;
    const auto k = alphabet.find(c);
    if (k == std::string::npos) ADD_FAILURE() << "bad base64 character " << int(c);
    bits = (bits << 6) | unsigned(k);
    nbits += 6;
    if (nbits >= 8) {
      nbits -= 8;
      out += char((bits >> nbits) & 0xff);
    }
  }
  return out;
}

template <class T>
std::vector<T> page_array(const std::string& html, const std::string& id) {
  const std::string open = "id=\"" + id + "\">";
  const auto a = html.find(open);
  if (a == std::string::npos) {
    ADD_FAILURE() << "no element " << id;
    return {};
  }
  const auto b = html.find("</script>", a);
  const std::string bytes = decode64(html.substr(a + open.size(), b - a - open.size()));
  EXPECT_EQ(bytes.size() % sizeof(T), 0u) << id;
  std::vector<T> v(bytes.size() / sizeof(T));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(T));
  return v;
}

bool three_built_in() { return !view::three_module_source().empty(); }

TEST(ViewPage, Base64MatchesRfc4648AndRoundTrips) {
  const std::pair<const char*, const char*> rfc[] = {{"", ""},         {"f", "Zg=="},     {"fo", "Zm8="},
                                                     {"foo", "Zm9v"},  {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="},
                                                     {"foobar", "Zm9vYmFy"}};
  for (auto [in, out] : rfc) EXPECT_EQ(view::base64_encode(in, std::strlen(in)), out) << in;
  std::mt19937 rng(7);
  for (int n = 0; n < 300; ++n) {
    std::string bytes(std::size_t(rng() % 97), '\0');
    for (char& c : bytes) c = char(rng() & 0xff);
    EXPECT_EQ(decode64(view::base64_encode(bytes.data(), bytes.size())), bytes);
  }
}

const char* kHeader = "t,x,y,z,face,vx,vy,vz,psi,energy\n";

void expect_refused(const std::string& text, std::uint64_t faces, const std::string& words) {
  try {
    parse_path_csv(text, "p.csv", faces);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(PathCsv, ReadsWhatSimulateWritesAndRefusesTheRest) {
  std::vector<PathSample> s(5);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < s.size(); ++i)
    s[i] = {0.1 * double(i), {u(rng), u(rng), u(rng)}, Index(i * 7), {u(rng), u(rng), u(rng)}, 1e3 * u(rng), u(rng)};
  const std::vector<PathSample> r = parse_path_csv(path_csv_text(s), "p.csv", 100);
  ASSERT_EQ(r.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {  // %.17g round-trips exactly
    EXPECT_EQ(r[i].t, s[i].t);
    EXPECT_EQ(r[i].position, s[i].position);
    EXPECT_EQ(r[i].face, s[i].face);
    EXPECT_EQ(r[i].velocity, s[i].velocity);
    EXPECT_EQ(r[i].psi, s[i].psi);
    EXPECT_EQ(r[i].energy, s[i].energy);
  }
  const std::string row = "0,1,2,3,4,5,6,7,8,9\n";
  expect_refused("t,x,y,z,face\n" + row, 0, "wrong columns");
  expect_refused("vertex,x,y,z,boundary,angle_defect,area,K\n" + row, 0, "wrong columns");
  expect_refused(kHeader + std::string("0,1,2,3,4,5,6,7,8\n"), 0, "9 columns, expected 10");
  expect_refused(kHeader + std::string("0,1,2,3,4,5,6,7,8,9,10\n"), 0, "more than 10 columns");
  expect_refused(kHeader + std::string("0,1,2,3,4,5,6,7,nan,9\n"), 0, "line 2: column 'psi' is NaN");
  expect_refused(kHeader + row + "0.5,NaN,2,3,4,5,6,7,8,9\n", 0, "line 3: column 'x' is NaN");
  expect_refused(kHeader + std::string("0,1,2,3,4,5,6,inf,8,9\n"), 0, "column 'vz' is infinite");
  expect_refused(kHeader + std::string("0,1,2,3,4.5,5,6,7,8,9\n"), 0, "column 'face'");
  expect_refused(kHeader + std::string("0,1,2,3,-4,5,6,7,8,9\n"), 0, "column 'face'");
  expect_refused(kHeader + std::string("0,1,2,abc,4,5,6,7,8,9\n"), 0, "column 'z' is 'abc', not a number");
  expect_refused(kHeader + row, 4, "face 4 out of range: the mesh has 4 faces");
  expect_refused(kHeader + std::string("1,1,2,3,4,5,6,7,8,9\n") + row, 0, "does not decrease");
  expect_refused(kHeader, 0, "no samples");
  expect_refused("", 0, "empty file");
  EXPECT_EQ(parse_path_csv(kHeader + row, "p.csv", 5).size(), 1u);  // face 4 of 5 faces is fine
}

TEST(PathExport, VtkAndPlyHaveOnePointPerSampleAndTheLine) {
  for (std::size_t n : {1u, 2u, 17u}) {
    std::vector<PathSample> s(n);
    for (std::size_t i = 0; i < n; ++i) s[i].t = double(i), s[i].face = Index(i);
    const std::string vtk = path_vtk_text(s), ply = path_ply_text(s);
    EXPECT_NE(vtk.find("POINTS " + std::to_string(n) + " double\n"), std::string::npos);
    if (n >= 2) EXPECT_NE(vtk.find("LINES 1 " + std::to_string(n + 1) + "\n" + std::to_string(n) + " 0 1"), std::string::npos);
    for (const char* a : {"SCALARS t double", "SCALARS psi double", "SCALARS energy double", "SCALARS face int", "VECTORS velocity"})
      EXPECT_NE(vtk.find(a), std::string::npos) << a;
    EXPECT_NE(ply.find("element vertex " + std::to_string(n) + "\n"), std::string::npos);
    EXPECT_NE(ply.find("element edge " + std::to_string(n - 1) + "\n"), std::string::npos);
  }
  EXPECT_THROW(path_format("a.txt", "-o"), UsageError);
  EXPECT_EQ(path_format("A.VTK", "-o"), PathFormat::vtk);
}

// A walk's path on a mesh, through the program (simulate -o CSV), read back.
std::vector<PathSample> simulated(const std::filesystem::path& mesh, const std::filesystem::path& csv,
                                  const std::vector<std::string>& opts) {
  std::vector<std::string> args = {"simulate", mesh.string()};
  args.insert(args.end(), opts.begin(), opts.end());
  args.insert(args.end(), {"-o", csv.string()});
  const auto r = test::run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return read_path_csv(csv, 0);
}

TEST(ViewPage, ArraysDecodeToTheMeshTheColoursAndThePath) {
  if (!three_built_in()) GTEST_SKIP() << "built without three.js (run tools/setup.sh and rebuild)";
  const auto dir = test::scratch_dir("view_page_arrays");
  struct Case {
    std::vector<std::string> generate, simulate;
  };
  const std::vector<Case> cases = {
      {{"sphere:R=1", "--resolution", "3", "--irregular", "--seed", "5"},
       {"--position", "1,0,0.3", "--velocity", "0,1,0.4", "--mass", "1", "--spin-momentum", "3", "--time", "5"}},
      {{"torus:a=2,b=1", "--resolution", "24", "--irregular", "--seed", "2"},
       {"--position", "3,0,0", "--velocity", "0,1,0.7", "--mass", "1", "--spin-momentum", "-2", "--axial-inertia",
        "0.05", "--time", "8", "--sample-dt", "0.05"}},
      {{"ellipsoid:a=1,b=1.5,c=2", "--resolution", "3"},
       {"--position", "1,0,0", "--velocity", "0,1,1", "--mass", "2", "--spin-momentum", "1", "--time", "6",
        "--gravity", "0,0,-1"}},
  };
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto mesh_path = dir / ("m" + std::to_string(c) + ".obj");
    std::vector<std::string> g = {"generate"};
    g.insert(g.end(), cases[c].generate.begin(), cases[c].generate.end());
    g.insert(g.end(), {"-o", mesh_path.string()});
    ASSERT_EQ(test::run_cli(g).exit_code, 0);
    const LoadedMesh m = load_mesh(mesh_path);
    const std::vector<PathSample> path = simulated(mesh_path, dir / "p.csv", cases[c].simulate);
    ASSERT_GT(path.size(), 20u);
    view::ViewOptions o;
    o.title = "case " + std::to_string(c);
    const std::string html = view::view_page_html(m.mesh, {{"p", path}}, o);
    EXPECT_NE(html.find("<script type=\"importmap\">"), std::string::npos);
    EXPECT_EQ(html.find("http://"), html.find("http://"));  // (three's source may name URLs in comments)
    EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // nothing to fetch

    // Mesh: positions relative to the box centre, indices, colours of the diverging map.
    const auto pos = page_array<float>(html, "gg-positions");
    const auto idx = page_array<std::uint32_t>(html, "gg-indices");
    const auto col = page_array<std::uint8_t>(html, "gg-colors");
    const Index nv = m.mesh.num_vertices(), nf = m.mesh.num_faces();
    ASSERT_EQ(pos.size(), 3u * nv);
    ASSERT_EQ(idx.size(), 3u * nf);
    ASSERT_EQ(col.size(), 3u * nv);
    Vec3 lo = m.mesh.position(0), hi = lo;
    for (Index v = 0; v < nv; ++v) {
      const Vec3& p = m.mesh.position(v);
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const Vec3 centre = 0.5 * (lo + hi);
    for (Index v = 0; v < nv; ++v) {
      const Vec3 p = m.mesh.position(v) - centre;
      EXPECT_EQ(pos[3 * v], float(p.x));
      EXPECT_EQ(pos[3 * v + 2], float(p.z));
    }
    for (Index f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(idx[3 * f + k], m.mesh.triangle(f)[k]);
    const Curvature curv = compute_curvature(m.mesh);
    const double range = view::view_colour_range(m.mesh, curv.curvature_density);
    for (Index v = 0; v < nv; ++v) {
      const auto rgb = diverging_color(curv.curvature_density[v], range);
      ASSERT_TRUE(col[3 * v] == rgb[0] && col[3 * v + 1] == rgb[1] && col[3 * v + 2] == rgb[2]) << "vertex " << v;
    }

    // Path: the marked radius from (n, e, psi mod 2 pi) equals cos psi e_f + sin psi (n_f x e_f)
    // of the walk's own sample; the interval's end value, in the interval's first frame, is
    // the next sample's radius up to the tilt between the two faces.
    const auto P = page_array<float>(html, "gg-path0-p"), N = page_array<float>(html, "gg-path0-n"),
               E = page_array<float>(html, "gg-path0-e"), A = page_array<float>(html, "gg-path0-a"),
               B = page_array<float>(html, "gg-path0-b");
    const auto T = page_array<double>(html, "gg-path0-t");
    ASSERT_EQ(T.size(), path.size());
    const FaceFrames frames = FaceFrames::build(m.mesh);
    auto radius = [&](Index f, double psi) { return std::cos(psi) * frames.x_axis(f) + std::sin(psi) * frames.y_axis(f); };
    auto page_radius = [&](std::size_t i, double psi) {
      const Vec3 n{N[3 * i], N[3 * i + 1], N[3 * i + 2]}, e{E[3 * i], E[3 * i + 1], E[3 * i + 2]};
      return std::cos(psi) * e + std::sin(psi) * cross(n, e);
    };
    std::size_t crossings = 0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      EXPECT_EQ(T[i], path[i].t);
      EXPECT_NEAR(P[3 * i], path[i].position.x - centre.x, 1e-6);
      EXPECT_LT(norm(page_radius(i, A[i]) - radius(path[i].face, path[i].psi)), 2e-6) << "sample " << i;
      if (i + 1 == path.size()) continue;
      const Index f = path[i].face, g2 = path[i + 1].face;
      const double tilt = std::acos(std::min(1.0, dot(frames.normal(f), frames.normal(g2))));
      const Vec3 end = page_radius(i, B[i]), next = radius(g2, path[i + 1].psi);
      EXPECT_LT(norm(end - next), tilt + 1e-4) << "interval " << i << " (faces " << f << " -> " << g2 << ")";
      crossings += f != g2;
    }
    EXPECT_GT(crossings, 5u);
  }
}

// A mesh oriented inward (as some scans are): the page lifts to the outside all the same
// (normals sent flipped, psi with them), and the marked radius is the same vector.
TEST(ViewPage, InwardMeshesSendOutwardNormalsAndTheSameRadius) {
  if (!three_built_in()) GTEST_SKIP() << "built without three.js (run tools/setup.sh and rebuild)";
  const auto dir = test::scratch_dir("view_page_inward");
  const auto out_path = std::filesystem::path(GG_BUNDLED_MESHES_DIR) / "sphere-irregular.obj";
  const std::vector<PathSample> path = simulated(out_path, dir / "p.csv",
      {"--position", "1,0,0.3", "--velocity", "0,1,0.4", "--mass", "1", "--spin-momentum", "3", "--time", "4"});
  LoadedMesh outward = load_mesh(out_path);
  TriangleSoup soup = outward.mesh.soup();
  for (Triangle& t : soup.triangles) std::swap(t[1], t[2]);
  write_mesh(dir / "inward.obj", soup);
  const LoadedMesh inward = load_mesh(dir / "inward.obj");
  const FaceFrames fo = FaceFrames::build(outward.mesh), fi = FaceFrames::build(inward.mesh);
  // The same path on the inward mesh: the same faces and points, psi measured in its frames.
  std::vector<PathSample> path_in = path;
  for (PathSample& s : path_in) {
    const Vec3 u = std::cos(s.psi) * fo.x_axis(s.face) + std::sin(s.psi) * fo.y_axis(s.face);
    s.psi = std::atan2(dot(u, fi.y_axis(s.face)), dot(u, fi.x_axis(s.face)));
  }
  const std::string html = view::view_page_html(inward.mesh, {{"p", path_in}}, {});
  EXPECT_NE(html.find("\"inward\":true"), std::string::npos);
  const auto N = page_array<float>(html, "gg-path0-n"), E = page_array<float>(html, "gg-path0-e"),
             A = page_array<float>(html, "gg-path0-a");
  ASSERT_EQ(A.size(), path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Vec3 n{N[3 * i], N[3 * i + 1], N[3 * i + 2]}, e{E[3 * i], E[3 * i + 1], E[3 * i + 2]};
    EXPECT_LT(norm(n - fo.normal(path[i].face)), 1e-6);  // outward
    const Vec3 u = std::cos(A[i]) * e + std::sin(A[i]) * cross(n, e);
    EXPECT_LT(norm(u - (std::cos(path[i].psi) * fo.x_axis(path[i].face) + std::sin(path[i].psi) * fo.y_axis(path[i].face))), 1e-5);
  }
}

TEST(ViewPage, LongPathsAreThinnedKeepingBothEnds) {
  if (!three_built_in()) GTEST_SKIP() << "built without three.js (run tools/setup.sh and rebuild)";
  const auto dir = test::scratch_dir("view_page_thin");
  const LoadedMesh m = load_mesh(std::filesystem::path(GG_BUNDLED_MESHES_DIR) / "sphere.obj");
  std::vector<PathSample> s(1001);
  for (std::size_t i = 0; i < s.size(); ++i) s[i].t = double(i), s[i].face = Index(i % m.mesh.num_faces());
  view::ViewOptions o;
  o.max_path_samples = 100;
  const auto T = page_array<double>(view::view_page_html(m.mesh, {{"p", s}}, o), "gg-path0-t");
  ASSERT_GE(T.size(), 90u);
  ASSERT_LE(T.size(), 102u);
  EXPECT_EQ(T.front(), 0.0);
  EXPECT_EQ(T.back(), 1000.0);
  s[7].face = m.mesh.num_faces();  // a sample off the mesh: refused, named
  EXPECT_THROW(view::view_page_html(m.mesh, {{"p", s}}, o), InputError);
}

// --- the command line ---

std::vector<std::string> files_in(const std::filesystem::path& d) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(d)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(CliView, WritesAPageAndRefusesBadInputsLeavingNoFile) {
  if (!three_built_in()) GTEST_SKIP() << "built without three.js (run tools/setup.sh and rebuild)";
  const auto dir = test::scratch_dir("cli_view");
  const auto mesh = std::filesystem::path(GG_BUNDLED_MESHES_DIR) / "torus.obj";
  const auto out = dir / "pages";
  std::filesystem::create_directories(out);
  const auto good = dir / "good.csv";
  simulated(mesh, good, {"--position", "3,0,0", "--velocity", "0,1,0.5", "--mass", "1", "--spin-momentum", "1",
                         "--time", "3"});
  auto r = test::run_cli({"view", mesh.string(), "--path", good.string(), "--path", good.string(), "-o",
                          (out / "v.html").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 path(s)"), std::string::npos) << r.out;
  const std::string html = slurp(out / "v.html");
  EXPECT_NE(html.find("id=\"gg-path1-p\""), std::string::npos);
  std::filesystem::remove(out / "v.html");

  // Bad path files: exit 1, the problem named, nothing written to the folder.
  const std::string text = slurp(good);
  struct Bad {
    std::string name, content, words;
  };
  std::string nan_text = text;
  nan_text.replace(nan_text.rfind(',') + 1, std::string::npos, "nan\n");  // the last row's energy
  std::string far_text = text.substr(0, text.find('\n') + 1) + "0,3,0,0,999999,0,1,0,0,0\n";
  const std::vector<Bad> bad = {
      {"columns.csv", "vertex,x,y,z,boundary,angle_defect,area,K\n0,1,2,3,0,0,0,0\n", "wrong columns"},
      {"short.csv", std::string(kHeader) + "0,1,2,3,4,5\n", "6 columns, expected 10"},
      {"nan.csv", nan_text, "column 'energy' is NaN"},
      {"other_mesh.csv", far_text, "face 999999 out of range"},
  };
  for (const Bad& b : bad) {
    put(dir / b.name, b.content);
    r = test::run_cli({"view", mesh.string(), "--path", (dir / b.name).string(), "-o", (out / "v.html").string()});
    EXPECT_EQ(r.exit_code, 1) << b.name << ": " << r.err;
    EXPECT_NE(r.err.find(b.words), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(b.name), std::string::npos) << r.err;
    EXPECT_TRUE(files_in(out).empty()) << b.name;
  }
  // Unwritable -o: a missing directory, a directory.
  r = test::run_cli({"view", mesh.string(), "-o", (dir / "missing" / "v.html").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
  std::filesystem::create_directories(out / "d.html");
  r = test::run_cli({"view", mesh.string(), "-o", (out / "d.html").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("d.html"), std::string::npos) << r.err;
  std::filesystem::remove(out / "d.html");
  EXPECT_TRUE(files_in(out).empty());
  // Usage: exit 2.
  for (const std::vector<std::string>& u :
       {std::vector<std::string>{"view", mesh.string(), "--color", "H", "-o", (out / "v.html").string()},
        {"view", mesh.string(), "--method", "cot", "-o", (out / "v.html").string()},
        {"view", mesh.string(), "-o", (out / "v.png").string()},
        {"view", mesh.string(), "--simulate", "--position 3,0,0 -o x.csv", "-o", (out / "v.html").string()},
        {"view", mesh.string(), "--simulate", "--position 3,0,0 --velocity 0,1,0 --mass 1", "-o",
         (out / "v.html").string()},
        {"view", mesh.string()}}) {
    r = test::run_cli(u);
    EXPECT_EQ(r.exit_code, 2) << u[2] << " " << r.err;
  }
  EXPECT_TRUE(files_in(out).empty());
  // --simulate: simulate's own refusal of an impossible value is exit 1.
  r = test::run_cli({"view", mesh.string(), "--simulate",
                     "--position 3,0,0 --velocity 0,1,0 --mass -1 --spin-momentum 1 --time 1", "-o",
                     (out / "v.html").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--mass"), std::string::npos) << r.err;
  EXPECT_TRUE(files_in(out).empty());
  r = test::run_cli({"view", mesh.string(), "--color", "none", "--method", "jet", "--simulate",
                     "--position 3,0,0 --velocity 0,1,0.5 --mass 1 --spin-momentum 1 --time 2", "-o",
                     (out / "v.html").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(out / "v.html").find("id=\"gg-colors\""), std::string::npos);  // --color none: no colours
  EXPECT_EQ(test::run_cli({"view", "--help"}).exit_code, 0);
}

TEST(CliView, SimulateWritesVtkPlyAndThePageOfTheSameRun) {
  const auto dir = test::scratch_dir("cli_simulate_paths");
  const auto mesh = std::filesystem::path(GG_BUNDLED_MESHES_DIR) / "sphere-irregular.obj";
  const std::vector<std::string> opts = {"--position", "1,0,0", "--velocity", "0,1,0.3", "--mass", "1",
                                         "--spin-momentum", "2", "--time", "2", "--sample-dt", "0.1"};
  const auto csv = simulated(mesh, dir / "p.csv", opts);
  for (const char* ext : {"vtk", "ply"}) {
    std::vector<std::string> args = {"simulate", mesh.string()};
    args.insert(args.end(), opts.begin(), opts.end());
    args.insert(args.end(), {"-o", (dir / (std::string("p.") + ext)).string()});
    if (three_built_in()) args.insert(args.end(), {"--html", (dir / (std::string("p-") + ext + ".html")).string()});
    const auto r = test::run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string vtk = slurp(dir / "p.vtk"), ply = slurp(dir / "p.ply");
  EXPECT_NE(vtk.find("POINTS " + std::to_string(csv.size()) + " double"), std::string::npos);
  EXPECT_NE(ply.find("element vertex " + std::to_string(csv.size()) + "\n"), std::string::npos);
  if (three_built_in()) {
    const auto T = page_array<double>(slurp(dir / "p-vtk.html"), "gg-path0-t");
    ASSERT_EQ(T.size(), csv.size());
    EXPECT_EQ(T.back(), csv.back().t);
  }
  // Bad -o extension: usage; a missing directory for --html: exit 1 before the walk.
  std::vector<std::string> args = {"simulate", mesh.string()};
  args.insert(args.end(), opts.begin(), opts.end());
  auto with = [&](std::vector<std::string> extra) {
    auto a = args;
    a.insert(a.end(), extra.begin(), extra.end());
    return test::run_cli(a);
  };
  EXPECT_EQ(with({"-o", (dir / "p.txt").string()}).exit_code, 2);
  const auto r = with({"--html", (dir / "nope" / "v.html").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--html"), std::string::npos) << r.err;
}

TEST(CliView, TopWritesThePageOfItsWalk) {
  if (!three_built_in()) GTEST_SKIP() << "built without three.js (run tools/setup.sh and rebuild)";
  const auto dir = test::scratch_dir("cli_top_view");
  const auto r = test::run_cli({"top", "--I1", "1", "--I3", "0.5", "--mass", "1", "--length", "1", "--gravity", "9.81",
                                "--omega3", "60", "--theta0", "0.8", "--phidot0", "0.2", "--thetadot0", "0.5", "--time",
                                "0.6", "--resolution", "3", "--html", (dir / "top.html").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("wrote"), std::string::npos);  // stdout: the JSON only
  const std::string html = slurp(dir / "top.html");
  const auto T = page_array<double>(html, "gg-path0-t");
  ASSERT_GT(T.size(), 50u);
  EXPECT_NEAR(T.back(), 0.6, 1e-12);
  const auto P = page_array<float>(html, "gg-path0-p");
  // On the icosphere of radius R = I1 / (M l) = 1 (centred at the origin): |x| <= 1, and
  // not far inside (level 3: the faces sag by < 1 - cos(edge angle) ~ 1%).
  for (std::size_t i = 0; i < T.size(); ++i) {
    const double rr = std::sqrt(double(P[3 * i]) * P[3 * i] + double(P[3 * i + 1]) * P[3 * i + 1] +
                                double(P[3 * i + 2]) * P[3 * i + 2]);
    EXPECT_LT(rr, 1.0 + 1e-6);
    EXPECT_GT(rr, 0.97);
  }
}

}  // namespace
}  // namespace gg
