// The Python module `gyrogauss` (docs/python.md): the engine with numpy arrays in and out.
//
// Conventions (decided here, documented in docs/python.md):
// - Errors: gg::InputError -> gyrogauss.InputError, gg::UsageError -> gyrogauss.UsageError,
//   both subclasses of ValueError, with the library's (= the CLI's) messages; a file that
//   does not exist or cannot be read -> OSError with the same message.
// - Arrays out are numpy arrays that own the library's result buffers (no copy: the
//   std::vector is moved into a capsule); Mesh.vertices / Mesh.faces are read-only views of
//   the mesh itself. Arrays in are read once into the library's own layout (one copy).
// - The GIL is released around every computation (load, curvature, walks, studies).
// - Argument names are the CLI's option names with '-' -> '_' (spin_momentum, sample_dt).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "core/soup.h"
#include "core/vec.h"
#include "dynamics/locate.h"
#include "geometry/curvature.h"
#include "geometry/curvature_summary.h"
#include "geometry/face_frames.h"
#include "geometry/field_model.h"
#include "geometry/holonomy.h"
#include "geometry/transport.h"
#include "io/export.h"
#include "mesh/load.h"
#include "reconstruction/jet_curvature.h"
#include "reconstruction/jets.h"
#include "reconstruction/reconstructed_surface.h"
#include "reconstruction/surface_fields.h"
#include "report/report.h"
#include "studies/compare.h"
#include "studies/converge.h"
#include "studies/top_study.h"
#include "surfaces/surface.h"
#ifdef GG_HAVE_SIMULATE_MANY
#include "dynamics/simulate_many.h"
#endif

namespace py = pybind11;
using namespace py::literals;

namespace gg::python {
namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles (numpy views)");
static_assert(sizeof(Triangle) == 3 * sizeof(Index), "Triangle must be three packed indices (numpy views)");

// ---------------------------------------------------------------------------------------
// Arrays

// A numpy array owning `v` (moved, not copied), of the given shape.
template <class T>
py::array_t<T> adopt(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owned->data(), owner);
}
template <class T>
py::array_t<T> adopt(std::vector<T>&& v) {
  const auto n = py::ssize_t(v.size());
  return adopt(std::move(v), {n});
}
// A vector of Vec3 as an n x 3 float64 array (moved).
py::array_t<double> adopt_vec3(std::vector<Vec3>&& v) {
  auto* owned = new std::vector<Vec3>(std::move(v));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<Vec3>*>(p); });
  return py::array_t<double>({py::ssize_t(owned->size()), py::ssize_t(3)},
                             reinterpret_cast<const double*>(owned->data()), owner);
}
template <class T>
py::array_t<T> copy_span(std::span<const T> s) {
  return adopt(std::vector<T>(s.begin(), s.end()));
}
py::array_t<double> vec3_array(const Vec3& v) {
  py::array_t<double> a(3);
  auto m = a.mutable_unchecked<1>();
  m(0) = v.x, m(1) = v.y, m(2) = v.z;
  return a;
}

std::string dtype_name(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// An (n, 3) array of the given kind from anything numpy reads; ValueError naming `what`.
// kind 'f': float64 exactly (a float32 or integer array is refused, not silently widened);
// kind 'i': any signed or unsigned integer dtype.
py::array as_n_by_3(py::handle obj, const char* what, char kind) {
  py::array a;
  if (py::isinstance<py::array>(obj)) {
    a = py::reinterpret_borrow<py::array>(obj);
  } else {
    try {
      a = py::module_::import("numpy").attr("asarray")(obj);
    } catch (py::error_already_set& e) {
      throw py::value_error(std::string(what) + " is not an array: " + e.what());
    }
  }
  const char k = a.dtype().kind();
  if (kind == 'f' && !(k == 'f' && a.itemsize() == 8))
    throw py::value_error(std::string(what) + " must have dtype float64, got " + dtype_name(a) +
                          " (convert with numpy.asarray(" + what + ", dtype=numpy.float64))");
  if (kind == 'i' && k != 'i' && k != 'u')
    throw py::value_error(std::string(what) + " must have an integer dtype, got " + dtype_name(a));
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
    shape += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error(std::string(what) + " must have shape (n, 3), got " + shape);
  }
  return a;
}

// One 3-vector (a sequence of three finite numbers); ValueError naming the argument.
Vec3 as_vec3(py::handle obj, const char* what) {
  py::array_t<double, py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::forcecast>::ensure(obj);
  } catch (py::error_already_set&) {
  }
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
    throw py::value_error(std::string(what) + " must be three numbers (x, y, z)");
  auto r = a.unchecked<1>();
  const Vec3 v{r(0), r(1), r(2)};
  if (!is_finite(v)) throw py::value_error(std::string(what) + " has a non-finite component");
  return v;
}

std::string vec3_text(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", v.x, v.y, v.z);
  return buf;
}

py::object json_loads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// ---------------------------------------------------------------------------------------
// Mesh

// A loaded, validated mesh (what every command works on) with the report of loading and
// the face frames / transport, built on first use.
struct Mesh {
  std::shared_ptr<const LoadedMesh> loaded;
  std::string name;
  mutable std::shared_ptr<const FaceFrames> frames_;
  mutable std::shared_ptr<const FaceTransport> transport_;
#ifdef GG_HAVE_SIMULATE_MANY
  mutable std::shared_ptr<const MeshLocator> locator_;
  // The spatial index of simulate_many's starts, built on first use (O(F log F)) and kept.
  const MeshLocator& locator() const {
    if (!locator_) locator_ = std::make_shared<const MeshLocator>(MeshLocator::build(mesh()));
    return *locator_;
  }
#endif
  Vec3 bbox_min() const {
    Vec3 lo{1e300, 1e300, 1e300};
    for (const Vec3& p : mesh().positions()) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    return lo;
  }
  Vec3 bbox_max() const {
    Vec3 hi{-1e300, -1e300, -1e300};
    for (const Vec3& p : mesh().positions()) hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    return hi;
  }

  const HalfedgeMesh& mesh() const { return loaded->mesh; }
  const FaceFrames& frames() const {
    if (!frames_) frames_ = std::make_shared<const FaceFrames>(FaceFrames::build(mesh()));
    return *frames_;
  }
  const FaceTransport& transport() const {
    if (!transport_) transport_ = std::make_shared<const FaceTransport>(FaceTransport::build(mesh(), frames()));
    return *transport_;
  }
};

LoadOptions load_options(bool repair, double weld_tolerance) {
  LoadOptions o;
  o.repair = repair;
  o.weld_tolerance = weld_tolerance;
  return o;
}

Mesh mesh_from_arrays(py::handle V, py::handle F, bool repair, double weld_tolerance) {
  const py::array va = as_n_by_3(V, "V", 'f');
  const py::array fa = as_n_by_3(F, "F", 'i');
  TriangleSoup soup;
  const py::ssize_t n = va.shape(0), m = fa.shape(0);
  soup.positions.resize(std::size_t(n));
  soup.triangles.resize(std::size_t(m));
  // One copy each into the library's layout, any strides. NaN and indices >= n are left
  // to the library's validation (the same refusal as for a file).
  {
    auto v = va.unchecked<double, 2>();
    for (py::ssize_t i = 0; i < n; ++i) soup.positions[std::size_t(i)] = {v(i, 0), v(i, 1), v(i, 2)};
  }
  const auto read_indices = [&](auto r) {
    for (py::ssize_t i = 0; i < m; ++i)
      for (int k = 0; k < 3; ++k) {
        const long double x = static_cast<long double>(r(i, k));
        if (x < 0 || x >= static_cast<long double>(kInvalidIndex))
          throw py::value_error("F[" + std::to_string(i) + ", " + std::to_string(k) + "] = " +
                                std::to_string(static_cast<long long>(r(i, k))) +
                                " is not a vertex index (expected 0 <= index < " + std::to_string(n) + ")");
        soup.triangles[std::size_t(i)][std::size_t(k)] = Index(r(i, k));
      }
  };
  const char k = fa.dtype().kind();
  const auto sz = fa.itemsize();
  if (k == 'i' && sz == 8) read_indices(fa.unchecked<std::int64_t, 2>());
  else if (k == 'i' && sz == 4) read_indices(fa.unchecked<std::int32_t, 2>());
  else if (k == 'i' && sz == 2) read_indices(fa.unchecked<std::int16_t, 2>());
  else if (k == 'i' && sz == 1) read_indices(fa.unchecked<std::int8_t, 2>());
  else if (k == 'u' && sz == 8) read_indices(fa.unchecked<std::uint64_t, 2>());
  else if (k == 'u' && sz == 4) read_indices(fa.unchecked<std::uint32_t, 2>());
  else if (k == 'u' && sz == 2) read_indices(fa.unchecked<std::uint16_t, 2>());
  else if (k == 'u' && sz == 1) read_indices(fa.unchecked<std::uint8_t, 2>());
  else throw py::value_error("F must have an integer dtype, got " + dtype_name(fa));
  Mesh out;
  out.name = "mesh";
  {
    py::gil_scoped_release release;
    out.loaded = std::make_shared<const LoadedMesh>(load_soup(std::move(soup), load_options(repair, weld_tolerance), "mesh"));
  }
  return out;
}

// A missing, unreadable or non-regular file is an OSError; everything else the library
// refuses is an InputError (ValueError). The message is the library's either way.
[[noreturn]] void rethrow_as_file_error_if_unreadable(const std::string& path, const InputError& e) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  const bool regular = exists && fs::is_regular_file(path, ec);
  bool readable = false;
  if (regular) {
    std::ifstream in(path, std::ios::binary);
    readable = bool(in);
  }
  if (!exists) {
    PyErr_SetObject(PyExc_FileNotFoundError,
                    py::make_tuple(int(ENOENT), std::string(e.what()), path).ptr());
    throw py::error_already_set();
  }
  if (!regular || !readable) {
    PyErr_SetObject(regular ? PyExc_PermissionError : PyExc_IsADirectoryError,
                    py::make_tuple(int(regular ? EACCES : EISDIR), std::string(e.what()), path).ptr());
    throw py::error_already_set();
  }
  throw e;
}

Mesh load(const std::string& path, bool repair, double weld_tolerance) {
  Mesh out;
  out.name = path;
  try {
    py::gil_scoped_release release;
    out.loaded = std::make_shared<const LoadedMesh>(load_mesh(path, load_options(repair, weld_tolerance)));
  } catch (const InputError& e) {
    rethrow_as_file_error_if_unreadable(path, e);
  }
  return out;
}

py::array vertices_view(const py::object& self) {
  const Mesh& m = self.cast<const Mesh&>();
  const auto p = m.mesh().positions();
  py::array_t<double> a({py::ssize_t(p.size()), py::ssize_t(3)}, reinterpret_cast<const double*>(p.data()), self);
  a.attr("setflags")("write"_a = false);
  return a;
}
py::array faces_view(const py::object& self) {
  const Mesh& m = self.cast<const Mesh&>();
  const auto t = m.mesh().triangles();
  py::array_t<Index> a({py::ssize_t(t.size()), py::ssize_t(3)}, reinterpret_cast<const Index*>(t.data()), self);
  a.attr("setflags")("write"_a = false);
  return a;
}

// ---------------------------------------------------------------------------------------
// Options shared by several functions (the CLI's --jet-degree, --jet-rings, --jet-fitter)

JetOptions jet_options(int degree, int rings, const std::string& fitter) {
  JetOptions o;
  o.degree = parse_jet_degree(std::to_string(degree));
  if (rings < 1 || rings > kMaxJetRings)
    throw UsageError("--jet-rings must be in 1.." + std::to_string(kMaxJetRings) + ", not " + std::to_string(rings));
  o.min_rings = rings;
  o.fitter = parse_jet_fitter(fitter);
  return o;
}

// The start of compare / converge: position and velocity together, or neither (speed).
bool explicit_start(const py::object& position, const py::object& velocity, bool speed_given, Vec3& p, Vec3& v) {
  if (!explicit_start_given(!position.is_none(), !velocity.is_none(), speed_given)) return false;
  p = as_vec3(position, "position");
  v = as_vec3(velocity, "velocity");
  check_start_velocity(v);
  return true;
}

bool names_file(const std::string& s) {
  std::error_code ec;
  return std::filesystem::is_regular_file(s, ec);
}

// ---------------------------------------------------------------------------------------
// Commands

py::dict curvature(const Mesh& m, const std::string& method, const std::string& area, const std::string& reference,
                   int jet_degree, int jet_rings, const std::string& jet_fitter) {
  const VertexAreaKind area_kind = parse_vertex_area_kind(area);
  if (method != "defect" && method != "jet")
    throw UsageError("unknown --method '" + method + "' (expected defect or jet)");
  const bool jet_method = method == "jet";
  const JetOptions jo = jet_options(jet_degree, jet_rings, jet_fitter);
  std::unique_ptr<Surface> ref;
  if (!reference.empty()) ref = parse_surface(reference);
  const HalfedgeMesh& mesh = m.mesh();
  Curvature c;
  std::optional<Jets> jets;
  JetCurvatureColumns jc;
  CurvatureSummary summary;
  std::optional<CurvatureError> err;
  {
    py::gil_scoped_release release;
    c = compute_curvature(mesh, {area_kind});
    if (jet_method) {
      // As gyrogauss curvature --method jet: K becomes the jets' K (0 at isolated vertices).
      jets = fit_vertex_jets(mesh, jo);
      jc = apply_jet_curvature(*jets, c);
    }
    summary = summarize_curvature(mesh, c);
    if (ref) err = compare_with_surface(mesh, c, *ref);
  }
  const auto gb = [](const GaussBonnet& g) {
    return py::dict("sum_angle_defect"_a = g.sum_angle_defect, "sum_boundary_turning"_a = g.sum_boundary_turning,
                    "euler_characteristic"_a = g.euler_characteristic, "two_pi_chi"_a = g.two_pi_chi,
                    "residual"_a = g.residual);
  };
  py::list comps;
  for (const GaussBonnet& g : c.components) comps.append(gb(g));
  py::dict d;
  d["vertices"] = mesh.num_vertices();
  d["faces"] = mesh.num_faces();
  d["area_kind"] = to_string(area_kind);
  d["method"] = method;
  d["gauss_bonnet"] = gb(c.total);
  d["components"] = comps;
  d["K_min"] = summary.K_min;
  d["K_max"] = summary.K_max;
  d["total_area"] = summary.total_area;
  std::vector<std::uint8_t> boundary = std::move(c.boundary);
  d["boundary"] = adopt(std::move(boundary)).attr("view")("bool");
  d["angle_sum"] = adopt(std::move(c.angle_sum));
  d["angle_defect"] = adopt(std::move(c.angle_defect));
  d["boundary_turning"] = adopt(std::move(c.boundary_turning));
  d["area"] = adopt(std::move(c.vertex_area));
  d["face_area"] = adopt(std::move(c.face_area));
  d["K"] = adopt(std::move(c.curvature_density));
  if (jets) {
    d["H"] = adopt(std::move(jc.H));
    d["k1"] = adopt(std::move(jc.k1));
    d["k2"] = adopt(std::move(jc.k2));
    d["jet"] = py::dict("degree"_a = jets->degree, "fallbacks"_a = jets->fallbacks,
                        "boundary_vertices"_a = jets->boundary_vertices, "max_rings"_a = jets->max_rings,
                        "max_condition"_a = jets->max_condition, "sum_K_area"_a = jc.sum_K_area,
                        "sum_K_area_minus_two_pi_chi"_a = jc.sum_K_area - c.total.two_pi_chi);
  }
  if (err) {
    d["error"] = py::dict("max"_a = err->max, "l2"_a = err->l2, "reference"_a = ref->spec());
    d["K_exact"] = adopt(std::move(err->exact));
    d["K_error"] = adopt(std::move(err->error));
  }
  return d;
}

py::dict field_model(const Mesh& m, const std::string& field, const std::string& reference, int jet_degree,
                     int jet_rings, const std::string& jet_fitter) {
  const FieldModelKind kind = parse_field_model_kind(field);
  FieldSources sources;
  sources.jets = jet_options(jet_degree, jet_rings, jet_fitter);
  std::unique_ptr<Surface> ref;
  if (!reference.empty()) ref = parse_surface(reference);
  sources.reference = ref.get();
  if (kind == FieldModelKind::exact && !ref)
    throw UsageError("--field exact needs --reference SURFACE (the analytic surface the mesh approximates)");
  FieldModel f;
  {
    py::gil_scoped_release release;
    f = build_field_model(m.mesh(), kind, sources);
  }
  const Index nf = m.mesh().num_faces();
  std::vector<double> corners = f.corner_values(), mean(nf);
  for (Index i = 0; i < nf; ++i) mean[i] = f.face_mean(i);
  return py::dict("field"_a = to_string(kind), "constant_in_face"_a = f.constant_in_face(),
                  "corner_values"_a = adopt(std::move(corners), {py::ssize_t(nf), 3}), "face_mean"_a = adopt(std::move(mean)),
                  "face_flux"_a = copy_span(f.face_flux()), "vertex_values"_a = copy_span(f.vertex_values()),
                  "vertex_measure"_a = copy_span(f.vertex_measure()), "total_flux"_a = f.total_flux(),
                  "total_vertex_measure"_a = f.total_vertex_measure(), "galerkin_residual"_a = f.galerkin_residual());
}

std::vector<Index> face_list(py::handle faces, const char* what, Index num_faces) {
  py::array a = py::module_::import("numpy").attr("asarray")(faces);
  if (a.ndim() != 1) throw py::value_error(std::string(what) + " must be a one-dimensional sequence of face indices");
  if (a.size() > 0 && a.dtype().kind() != 'i' && a.dtype().kind() != 'u')
    throw py::value_error(std::string(what) + " must hold integers, got dtype " + dtype_name(a));
  py::array_t<long long, py::array::forcecast> b(a);
  auto r = b.unchecked<1>();
  std::vector<Index> out(std::size_t(b.size()));
  for (py::ssize_t i = 0; i < b.size(); ++i) {
    if (r(i) < 0 || r(i) >= (long long)num_faces)
      throw InputError(std::string(what) + ": face " + std::to_string(r(i)) + " at position " + std::to_string(i + 1) +
                       " is out of range (the mesh has " + std::to_string(num_faces) + " faces)");
    out[std::size_t(i)] = Index(r(i));
  }
  return out;
}

py::dict holonomy(const Mesh& m, const py::object& vertex, const py::object& loop) {
  if (vertex.is_none() == loop.is_none()) throw UsageError("holonomy needs exactly one of --vertex or --loop");
  const HalfedgeMesh& mesh = m.mesh();
  const bool by_vertex = !vertex.is_none();
  long long v = -1;
  std::vector<Index> faces;
  if (by_vertex) {
    if (!py::isinstance<py::int_>(vertex) || py::isinstance<py::bool_>(vertex))
      throw UsageError("--vertex expects a vertex index (an integer)");
    v = vertex.cast<long long>();
    if (v < 0 || v >= (long long)mesh.num_vertices())
      throw InputError("--vertex " + std::to_string(v) + " is out of range (the mesh has " +
                       std::to_string(mesh.num_vertices()) + " vertices)");
  } else {
    faces = face_list(loop, "loop", mesh.num_faces());
    if (faces.size() > 3 && faces.back() == faces.front()) faces.pop_back();
    if (faces.size() < 3)
      throw InputError("loop: a loop needs at least 3 faces, got " + std::to_string(faces.size()));
  }
  LoopHolonomy h;
  {
    py::gil_scoped_release release;
    try {
      h = by_vertex ? vertex_ring_holonomy(mesh, m.frames(), m.transport(), Index(v))
                    : loop_holonomy(mesh, m.frames(), m.transport(), faces);
    } catch (const InputError& e) {
      throw InputError((by_vertex ? std::string("--vertex: ") : std::string("loop: ")) + e.what());
    }
  }
  const auto num = [](double x) { return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none()); };
  py::dict d("holonomy"_a = h.holonomy, "enclosed_angle_defect"_a = num(h.enclosed_angle_defect),
             "unwrapped_holonomy"_a = num(h.unwrapped), "total_turning"_a = num(h.total_turning),
             "encloses_disk"_a = h.encloses_disk, "enclosed_vertices"_a = h.enclosed_vertices.size(),
             "faces"_a = h.faces);
  if (by_vertex) d["vertex"] = v;
  if (!h.encloses_disk) d["region_note"] = h.region_note;
  d["enclosed_vertex_indices"] = adopt(std::move(h.enclosed_vertices));
  d["crossings"] = adopt(std::move(h.crossings));
  return d;
}

py::dict transport(const Mesh& m, py::handle faces_obj, py::handle vector_obj) {
  const HalfedgeMesh& mesh = m.mesh();
  const std::vector<Index> faces = face_list(faces_obj, "faces", mesh.num_faces());
  if (faces.empty()) throw InputError("faces: the path lists no faces");
  const Vec3 w3 = as_vec3(vector_obj, "vector");
  const FaceFrames& frames = m.frames();
  // The tangent part of the vector in the first face (its normal component dropped).
  const Complex w = frames.vector_to_2d(faces.front(), w3);
  Complex out;
  std::vector<Index> crossings;
  {
    py::gil_scoped_release release;
    crossings = path_crossings(mesh, faces, false);
    out = transport_along_path(mesh, m.transport(), faces, w);
  }
  double angle = 0;  // sum of the crossing rotations (unwrapped turning of the frame)
  for (Index h : crossings) angle += m.transport().rotation_angle(h);
  return py::dict("vector"_a = vec3_array(frames.vector_to_3d(faces.back(), out)),
                  "start_vector"_a = vec3_array(frames.vector_to_3d(faces.front(), w)),
                  "vector_2d"_a = py::make_tuple(out.real(), out.imag()),
                  "start_vector_2d"_a = py::make_tuple(w.real(), w.imag()), "rotation_angle"_a = angle,
                  "faces"_a = faces, "crossings"_a = adopt(std::move(crossings)));
}

py::dict simulate(const Mesh& m, py::handle position, py::handle velocity, double mass, double spin_momentum,
                  std::optional<double> time, std::optional<long long> crossings, const std::string& field,
                  py::object gravity, double axial_inertia, const std::string& reference, const std::string& boundary,
                  std::optional<double> sample_dt, const std::string& geometry, int jet_degree, int jet_rings,
                  const std::string& jet_fitter, bool path) {
  report::SimulateRequest r;
  r.position = as_vec3(position, "position");
  r.velocity = as_vec3(velocity, "velocity");
  if (!gravity.is_none()) r.gravity = as_vec3(gravity, "gravity");
  r.position_text = vec3_text(r.position);
  r.mass = mass, r.spin_momentum = spin_momentum, r.axial_inertia = axial_inertia;
  r.time = time, r.crossings = crossings, r.sample_dt = sample_dt;
  r.field = field, r.boundary = boundary, r.geometry = geometry, r.reference = reference;
  r.jets = jet_options(jet_degree, jet_rings, jet_fitter);
  r.keep_path = path;
  report::SimulateReport out;
  {
    py::gil_scoped_release release;
    out = report::simulate(m.mesh(), r);
  }
  py::dict d = json_loads(out.json);
  if (path) {
    report::SimulatePath& p = out.path;
    d["path"] = py::dict("t"_a = adopt(std::move(p.t)), "positions"_a = adopt_vec3(std::move(p.position)),
                         "faces"_a = adopt(std::move(p.face)), "velocities"_a = adopt_vec3(std::move(p.velocity)),
                         "psi"_a = adopt(std::move(p.psi)), "energy"_a = adopt(std::move(p.energy)));
  }
  return d;
}


#ifdef GG_HAVE_SIMULATE_MANY
// An (k, 3) float64 array as a span of Vec3: the numpy buffer itself when it is
// C-contiguous float64 (no copy), else one copy into `storage`.
std::span<const Vec3> vec3_span(py::handle obj, const char* what, std::vector<Vec3>& storage, py::object& keep) {
  const py::array a = as_n_by_3(obj, what, 'f');
  keep = a;
  const py::ssize_t k = a.shape(0);
  if ((a.flags() & py::array::c_style) && a.itemsize() == 8)
    return {reinterpret_cast<const Vec3*>(a.data()), std::size_t(k)};
  storage.resize(std::size_t(k));
  auto r = a.unchecked<double, 2>();
  for (py::ssize_t i = 0; i < k; ++i) storage[std::size_t(i)] = {r(i, 0), r(i, 1), r(i, 2)};
  return storage;
}

// The shortest edge (the crossing cap of gyrogauss simulate uses it; mesh_info's value).
double shortest_edge(const HalfedgeMesh& mesh) {
  double e = 1e300;
  for (const Triangle& t : mesh.triangles())
    for (int i = 0; i < 3; ++i) e = std::min(e, norm(mesh.position(t[(i + 1) % 3]) - mesh.position(t[i])));
  return e;
}

py::dict simulate_many(const Mesh& m, py::handle positions, py::handle velocities, double mass, double spin_momentum,
                       std::optional<double> time, std::optional<long long> crossings, std::optional<int> threads,
                       const std::string& field, py::object gravity, double axial_inertia,
                       const std::string& reference, const std::string& boundary, py::object psi0,
                       const std::string& bad_starts, int jet_degree, int jet_rings, const std::string& jet_fitter,
                       int interleave) {
  std::vector<Vec3> ps, vs;
  py::object keep_p, keep_v;
  const std::span<const Vec3> P = vec3_span(positions, "positions", ps, keep_p);
  const std::span<const Vec3> Vv = vec3_span(velocities, "velocities", vs, keep_v);
  if (P.size() != Vv.size())
    throw py::value_error("positions and velocities must have the same length, got " + std::to_string(P.size()) +
                          " and " + std::to_string(Vv.size()));
  std::vector<double> psi;
  if (!psi0.is_none()) {
    py::array_t<double, py::array::forcecast> a(psi0);
    if (a.ndim() != 1 || std::size_t(a.shape(0)) != P.size())
      throw py::value_error("psi0 must be one number per start (" + std::to_string(P.size()) + ")");
    psi.assign(a.data(), a.data() + a.shape(0));
  }
  // The scalar checks of gyrogauss simulate (report::check_simulate_request) on a
  // representative start; the starts themselves are checked by simulate_many (naming the index).
  report::SimulateRequest q;
  q.velocity = Vec3{1, 0, 0};
  if (!gravity.is_none()) q.gravity = as_vec3(gravity, "gravity");
  q.mass = mass, q.spin_momentum = spin_momentum, q.axial_inertia = axial_inertia;
  q.time = time, q.crossings = crossings;
  q.field = field, q.boundary = boundary, q.reference = reference;
  report::check_simulate_request(q);
  ManyOptions many;
  if (threads) {
    if (*threads < 0) throw UsageError("threads must be >= 0 (0 or None: all cores), not " + std::to_string(*threads));
    many.threads = *threads;
  }
  if (interleave < 1) throw UsageError("interleave must be >= 1 (walks in turn per thread), not " + std::to_string(interleave));
  many.interleave = interleave;
  if (bad_starts == "refuse") many.bad_starts = BadStarts::refuse;
  else if (bad_starts == "report") many.bad_starts = BadStarts::report;
  else throw UsageError("unknown bad_starts '" + bad_starts + "' (expected refuse or report)");
  std::unique_ptr<Surface> ref;
  if (!reference.empty()) ref = parse_surface(reference);
  FieldSources sources;
  sources.jets = jet_options(jet_degree, jet_rings, jet_fitter);
  sources.reference = ref.get();
  const FieldModelKind kind = parse_field_model_kind(field);
  const BoundaryPolicy policy = parse_boundary_policy(boundary);

  std::vector<DiskResult> out;
  {
    py::gil_scoped_release release;
    const HalfedgeMesh& mesh = m.mesh();
    // Only what the walks read, given to the surface (as gyrogauss simulate does: the same
    // results, a constant field's values reused for the surface's own array).
    const WalkSurface surface =
        WalkSurface::build(mesh, build_field_model(mesh, kind, sources, FieldArrays::values),
                           DiskParameters{mass, spin_momentum, axial_inertia}, q.gravity);
    // The limits of gyrogauss simulate, with the fastest start's speed.
    double speed2 = 0;
    for (const Vec3& v : Vv) speed2 = std::max(speed2, norm2(v));
    const double min_edge = shortest_edge(mesh);
    const Vec3 lo = m.bbox_min(), hi = m.bbox_max();
    const double diagonal = norm(hi - lo);
    WalkLimits limits;
    if (time) limits.max_time = *time;
    if (crossings) limits.max_crossings = std::uint64_t(*crossings);
    const double vmax = std::sqrt(speed2 + 2.0 * norm(q.gravity) * diagonal);
    limits.crossing_cap_base = 1e7;
    limits.crossing_cap_per_time = 1e4 * vmax / std::max(min_edge, 1e-300);
    WalkOptions options;
    options.boundary = policy;
    out = simulate_many(surface, m.locator(), P, Vv, limits, options, many, psi);
  }
  const std::size_t k = out.size();
  std::vector<Vec3> fp(k), fv(k), sp(k), sv(k);
  std::vector<Index> face(k), start_face(k);
  std::vector<double> t(k), psi_out(k), hol(k), energy(k);
  std::vector<std::uint64_t> nc(k), nv(k), nb(k);
  std::vector<std::uint8_t> ok(k);
  py::list reasons, errors;
  bool any_error = false;
  for (std::size_t i = 0; i < k; ++i) {
    const DiskResult& d = out[i];
    fp[i] = d.position, fv[i] = d.velocity, sp[i] = d.start_position, sv[i] = d.start_velocity;
    face[i] = d.face, start_face[i] = d.start_face;
    t[i] = d.t, psi_out[i] = d.psi, hol[i] = d.holonomy, energy[i] = d.energy;
    nc[i] = d.crossings, nv[i] = d.vertex_events, nb[i] = d.boundary_events;
    ok[i] = d.ok;
    any_error = any_error || !d.ok;
  }
  // stop_reason as a numpy string array (one short string per disk, '' for a failed start).
  std::vector<std::string> names(k);
  std::size_t width = 1;
  for (std::size_t i = 0; i < k; ++i) {
    names[i] = out[i].ok ? to_string(out[i].stop_reason) : "";
    width = std::max(width, names[i].size());
  }
  py::array stop(py::dtype("U" + std::to_string(width)), py::array::ShapeContainer{py::ssize_t(k)});
  {
    auto* buf = static_cast<char32_t*>(stop.mutable_data());
    std::fill(buf, buf + k * width, U'\0');
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t c = 0; c < names[i].size(); ++c) buf[i * width + c] = char32_t(names[i][c]);
  }
  py::dict d("final_position"_a = adopt_vec3(std::move(fp)), "final_velocity"_a = adopt_vec3(std::move(fv)),
             "final_face"_a = adopt(std::move(face)), "t"_a = adopt(std::move(t)), "psi"_a = adopt(std::move(psi_out)),
             "holonomy"_a = adopt(std::move(hol)), "energy"_a = adopt(std::move(energy)),
             "crossings"_a = adopt(std::move(nc)), "vertex_events"_a = adopt(std::move(nv)),
             "boundary_events"_a = adopt(std::move(nb)), "stop_reason"_a = stop,
             "start_face"_a = adopt(std::move(start_face)), "start_position"_a = adopt_vec3(std::move(sp)),
             "start_velocity"_a = adopt_vec3(std::move(sv)));
  d["ok"] = adopt(std::move(ok)).attr("view")("bool");
  if (any_error) {
    for (const DiskResult& r : out) errors.append(r.error);
    d["error"] = errors;
  }
  d["threads"] = resolve_thread_count(many.threads);
  return d;
}

// The overhead benchmark's baseline (tools/bench/python_overhead.py): the library calls
// of curvature() / simulate_many() alone, in this process (same allocator state, same
// data), timed in C++ as CPU time of the calling thread. Not API.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
double cpp_baseline(const Mesh& m, const std::string& what, py::handle positions, py::handle velocities, double time,
                    int threads) {
  const HalfedgeMesh& mesh = m.mesh();
  if (what == "curvature") {
    py::gil_scoped_release release;
    const double t0 = thread_seconds();
    const Curvature c = compute_curvature(mesh);
    return thread_seconds() - t0;
  }
  if (what != "simulate_many") throw UsageError("cpp_baseline: curvature or simulate_many");
  std::vector<Vec3> ps, vs;
  py::object kp, kv;
  const std::span<const Vec3> P = vec3_span(positions, "positions", ps, kp);
  const std::span<const Vec3> V = vec3_span(velocities, "velocities", vs, kv);
  const MeshLocator& locator = m.locator();
  py::gil_scoped_release release;
  const double t0 = thread_seconds();
  const FieldModel fm = build_field_model(mesh, FieldModelKind::face, {});
  const WalkSurface surface = WalkSurface::build(mesh, fm, DiskParameters{1.0, 1.0, 1.0}, Vec3{});
  double speed2 = 0;
  for (const Vec3& v : V) speed2 = std::max(speed2, norm2(v));
  WalkLimits limits;
  limits.max_time = time;
  limits.crossing_cap_base = 1e7;
  limits.crossing_cap_per_time = 1e4 * std::sqrt(speed2) / std::max(shortest_edge(mesh), 1e-300);
  ManyOptions many;
  many.threads = threads;
  const std::vector<DiskResult> out = simulate_many(surface, locator, P, V, limits, WalkOptions{}, many);
  return thread_seconds() - t0;
}

void add_simulate_many(py::module_& m) {
  m.def("_cpp_baseline", &cpp_baseline, "mesh"_a, "what"_a, "positions"_a = py::none(), "velocities"_a = py::none(),
        "time"_a = 0.0, "threads"_a = 1,
        "The overhead benchmark's baseline (tools/bench/python_overhead.py): the library calls of curvature() "
        "or simulate_many() alone, timed in C++ (thread CPU seconds). Not API.");
  m.def("simulate_many", &simulate_many, "mesh"_a, "positions"_a, "velocities"_a, "mass"_a, "spin_momentum"_a,
        "time"_a = py::none(), "crossings"_a = py::none(), "threads"_a = py::none(), py::kw_only(),
        "field"_a = "face", "gravity"_a = py::none(), "axial_inertia"_a = 1.0, "reference"_a = "",
        "boundary"_a = "stop", "psi0"_a = py::none(), "bad_starts"_a = "refuse", "jet_degree"_a = 4,
        "jet_rings"_a = 1, "jet_fitter"_a = "own", "interleave"_a = kDefaultInterleave,
        "simulate_many(mesh, positions, velocities, mass, spin_momentum, time=None, crossings=None, threads=None, "
        "*, field='face', gravity=None, axial_inertia=1.0, reference='', boundary='stop', psi0=None, "
        "bad_starts='refuse', ..., interleave=4) -> dict\n\n"
        "One disk per row of positions / velocities ((k, 3) float64; a C-contiguous array is read in place), "
        "each placed and walked exactly as simulate() would (exactly one of time and crossings), in parallel "
        "with TBB on `threads` threads (None or 0: all cores), `interleave` walks in turn per thread (a speed "
        "setting: the next face of one is fetched while the others compute). The result depends on neither. "
        "Returns arrays in input order: final_position (k, 3), final_velocity (k, 3), final_face, t, psi, "
        "holonomy, energy, crossings, vertex_events, boundary_events, stop_reason (strings), start_face, "
        "start_position, start_velocity, ok (bool); 'error' (list of messages) when bad_starts='report' let a "
        "start fail; 'threads' used. bad_starts='refuse' (default): InputError naming the first bad start.");
}
#endif

Mesh generate(const std::string& surface, int resolution, bool irregular, unsigned long long seed,
              const std::string& output) {
  const std::unique_ptr<Surface> s = parse_surface(surface);
  GenerateOptions g;
  g.resolution = resolution;
  g.irregular = irregular;
  g.seed = seed;
  Mesh out;
  out.name = s->spec();
  {
    py::gil_scoped_release release;
    TriangleSoup soup = generate_mesh(*s, g);
    if (!output.empty()) write_mesh(output, soup);
    out.loaded = std::make_shared<const LoadedMesh>(load_soup(std::move(soup), {}, s->spec()));
  }
  return out;
}

py::dict compare(const std::string& surface, std::optional<int> resolution, bool irregular, unsigned long long seed,
                 const std::string& field, double mass, double spin_momentum, double axial_inertia,
                 std::optional<double> speed, const py::object& position, const py::object& velocity, double time,
                 const std::string& samples, int flux_levels, bool repair, double weld_tolerance, int jet_degree,
                 int jet_rings, const std::string& jet_fitter, bool trajectories) {
  // The checks and their order of gyrogauss compare (cmd_compare.cpp).
  const bool mesh_file = names_file(surface);
  std::unique_ptr<Surface> analytic;
  if (!mesh_file) {
    analytic = parse_surface(surface);
    if (!resolution) throw UsageError("compare SURFACE needs --resolution N (as for generate)");
  } else if (resolution || irregular) {
    throw UsageError("--resolution and --irregular are for a surface spec, not for the mesh file " + surface);
  }
  CompareOptions o;
  o.fields = parse_field_list(field, !mesh_file);
  o.jets = jet_options(jet_degree, jet_rings, jet_fitter);
  o.samples = parse_compare_samples(samples);
  o.sample_seed = seed;
  o.explicit_start = explicit_start(position, velocity, speed.has_value(), o.position, o.velocity);
  o.mass = mass, o.spin_momentum = spin_momentum, o.axial_inertia = axial_inertia;
  o.speed = speed.value_or(1.0);
  o.time = time;
  o.flux_quadrature_levels = flux_levels;
  o.keep_trajectories = trajectories;
  if (!(mass > 0) || !std::isfinite(mass)) throw InputError("--mass must be positive and finite");
  if (!std::isfinite(spin_momentum)) throw InputError("--spin-momentum must be finite");
  if (!(o.speed > 0) || !std::isfinite(o.speed)) throw InputError("--speed must be positive and finite");
  if (!(time > 0) || !std::isfinite(time)) throw InputError("--time must be positive and finite");
  if (flux_levels < 0 || flux_levels > 6) throw InputError("--flux-levels must be in 0..6");
  CompareResult r;
  {
    py::gil_scoped_release release;
    LoadedMesh lm;
    std::unique_ptr<ReconstructedSurface> reconstruction;
    if (mesh_file) {
      lm = load_mesh(surface, load_options(repair, weld_tolerance));
      reconstruction = std::make_unique<ReconstructedSurface>(ReconstructedSurface::build(lm.mesh, o.jets));
      reconstruction->set_label(std::filesystem::path(surface).filename().string());
    } else {
      GenerateOptions g;
      g.resolution = *resolution;
      g.irregular = irregular;
      g.seed = seed;
      lm = load_soup(generate_mesh(*analytic, g), {}, analytic->spec());
    }
    const Surface& s = analytic ? *analytic : static_cast<const Surface&>(*reconstruction);
    r = compare_with_surface(s, lm.mesh, o);
  }
  report::CompareContext c{surface, mesh_file, resolution.value_or(0), irregular, samples};
  py::dict d = json_loads(report::compare_json(r, o, c));
  if (trajectories) {
    py::list fields = d["fields"];
    for (std::size_t i = 0; i < r.fields.size(); ++i) {
      for (const char* side : {"mesh", "smooth"}) {
        const auto& pts = std::string(side) == "mesh" ? r.fields[i].mesh_path : r.fields[i].smooth_path;
        std::vector<double> t(pts.size());
        std::vector<Vec3> x(pts.size());
        for (std::size_t k = 0; k < pts.size(); ++k) t[k] = pts[k].t, x[k] = pts[k].position;
        fields[i][(std::string(side) + "_path").c_str()] =
            py::dict("t"_a = adopt(std::move(t)), "positions"_a = adopt_vec3(std::move(x)));
      }
    }
  }
  return d;
}

py::dict converge(const std::string& surface, int levels, std::optional<int> start_level, bool irregular,
                  unsigned long long seed, const std::string& quantity, const std::string& field,
                  const std::string& geometry, double time, double mass, double spin_momentum,
                  std::optional<double> speed, const py::object& position, const py::object& velocity, bool repair,
                  double weld_tolerance, int jet_degree, int jet_rings, const std::string& jet_fitter) {
  // The checks and their order of gyrogauss converge (cmd_converge.cpp).
  const bool mesh_file = names_file(surface);
  std::unique_ptr<Surface> s;
  if (!mesh_file) s = parse_surface(surface);
  else if (irregular) throw UsageError("--irregular is for a surface spec, not for the mesh file " + surface);
  ConvergeOptions o;
  o.quantity = parse_converge_quantity(quantity);
  o.fields = parse_field_list(field, !mesh_file);
  o.smooth_geometry = report::parse_geometry(geometry);
  o.jets = jet_options(jet_degree, jet_rings, jet_fitter);
  if (o.smooth_geometry && field != "face")
    throw UsageError("--geometry smooth studies the reconstruction itself: --field is for the mesh geometry");
  o.levels = levels;
  if (start_level && *start_level < 0)
    throw InputError("--start-level " + std::to_string(*start_level) + " out of range (must be >= 0)");
  o.start_level = start_level.value_or(-1);
  o.irregular = irregular;
  o.seed = seed;
  o.time = time;
  if (!(time > 0) || !std::isfinite(time)) throw InputError("--time must be positive and finite");
  o.explicit_start = explicit_start(position, velocity, speed.has_value(), o.position, o.velocity);
  if (!(mass > 0) || !std::isfinite(mass)) throw InputError("--mass must be positive and finite");
  if (!std::isfinite(spin_momentum)) throw InputError("--spin-momentum must be finite");
  o.speed = speed.value_or(1.0);
  if (!(o.speed > 0) || !std::isfinite(o.speed)) throw InputError("--speed must be positive and finite");
  o.mass = mass, o.spin_momentum = spin_momentum;
  if (s) converge_resolutions(*s, o);
  ConvergeResult r;
  {
    py::gil_scoped_release release;
    if (mesh_file) {
      const LoadedMesh lm = load_mesh(surface, load_options(repair, weld_tolerance));
      mesh_converge_subdivisions(lm.mesh.num_faces(), o);
      r = run_mesh_convergence_study(lm.mesh, std::filesystem::path(surface).filename().string(), o);
    } else {
      r = run_convergence_study(*s, o);
    }
  }
  return json_loads(report::converge_json(r, o, {surface, mesh_file, geometry, seed}));
}

py::dict top(double I1, double I3, double mass, double length, double gravity, double omega3, double theta0,
             double time, int resolution, double phidot0, double thetadot0, const std::string& field,
             const std::string& geometry, double samples_per_period, int jet_degree, int jet_rings,
             const std::string& jet_fitter, bool tracks) {
  TopStudyOptions o;
  o.top = {I1, I3, mass, length, gravity, omega3, theta0, 0.0, phidot0, thetadot0};
  o.time = time;
  o.resolution = resolution;
  o.field = parse_field_model_kind(field);
  o.smooth_geometry = report::parse_geometry(geometry);
  o.jets = jet_options(jet_degree, jet_rings, jet_fitter);
  if (o.smooth_geometry && field != "face")
    throw UsageError("--geometry smooth feels the reconstructed surface's own K: --field is for the mesh walk");
  o.samples_per_period = samples_per_period;
  if (resolution < 0 || resolution > kMaxIcosphereLevel)
    throw UsageError("--resolution " + std::to_string(resolution) + ": icosphere level out of range 0.." +
                     std::to_string(kMaxIcosphereLevel));
  TopStudyResult r;
  {
    py::gil_scoped_release release;
    r = run_top_study(o);
  }
  py::dict d = json_loads(report::top_json(r, o, {field, geometry, resolution, time}));
  if (tracks) {
    const auto track = [](TopTrack& t) {
      return py::dict("t"_a = adopt(std::move(t.t)), "theta"_a = adopt(std::move(t.theta)),
                      "phi"_a = adopt(std::move(t.phi)));
    };
    d["tracks"] = py::dict("mesh"_a = track(r.mesh_track), "rigid_body"_a = track(r.rigid_body_track),
                           "quadrature"_a = track(r.quadrature_track));
  }
  return d;
}

}  // namespace
}  // namespace gg::python

PYBIND11_MODULE(gyrogauss, m) {
  using namespace gg;
  using namespace gg::python;
  m.doc() =
      "gyrogauss: discrete differential geometry on triangle meshes (angle-defect curvature, parallel "
      "transport, holonomy) and the spinning disk that walks across the faces as a charge in a field equal to "
      "the Gaussian curvature. numpy arrays in and out; the same data as the command line's --json "
      "(docs/python.md).";
  m.attr("__version__") = "0.1.0";

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<UsageError> usage_error(m, "UsageError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const UsageError& e) {
      usage_error(e.what());
    }
  });
  input_error.doc() = "Bad input (exit 1 on the command line): an invalid mesh, impossible parameters. A ValueError.";
  usage_error.doc() = "A malformed request (exit 2 on the command line): unknown names, contradictory options. A ValueError.";

  py::class_<Mesh>(m, "Mesh",
                   "A validated triangle mesh (welded, checked; repaired on request), as every command uses it.\n\n"
                   "Mesh(V, F, repair=False, weld_tolerance=0.0): V an (n, 3) float64 array of positions, F an "
                   "(m, 3) integer array of vertex indices (any integer dtype). Refused as a file would be: "
                   "InputError (a ValueError) for non-finite positions, indices out of range, degenerate or "
                   "non-manifold faces (unless repair=True fixes them); ValueError for a wrong dtype or shape. "
                   "V and F are copied once into the mesh.")
      .def(py::init(&mesh_from_arrays), "V"_a, "F"_a, py::kw_only(), "repair"_a = false, "weld_tolerance"_a = 0.0)
      .def_property_readonly("vertices", &vertices_view,
                             "(n, 3) float64, read-only view of the vertex positions (after welding / repair)")
      .def_property_readonly("faces", &faces_view, "(m, 3) uint32, read-only view of the triangles' vertex indices")
      .def_property_readonly("num_vertices", [](const Mesh& s) { return s.mesh().num_vertices(); }, "n")
      .def_property_readonly("num_faces", [](const Mesh& s) { return s.mesh().num_faces(); }, "m")
      .def_property_readonly("name", [](const Mesh& s) { return s.name; }, "the file it was loaded from, or a label")
      .def_property_readonly("warnings", [](const Mesh& s) { return s.loaded->report.warnings; },
                             "importer warnings and harmless findings (the CLI prints them as 'warning:')")
      .def_property_readonly("repairs", [](const Mesh& s) { return s.loaded->report.repair.changes; },
                             "what repair=True changed (the CLI prints them as 'repair:')")
      .def("__repr__", [](const Mesh& s) {
        return "<gyrogauss.Mesh '" + s.name + "': " + std::to_string(s.mesh().num_vertices()) + " vertices, " +
               std::to_string(s.mesh().num_faces()) + " faces>";
      });

  m.def("load", &load, "path"_a, "repair"_a = false, "weld_tolerance"_a = 0.0,
        "load(path, repair=False, weld_tolerance=0.0) -> Mesh\n\n"
        "Read a mesh file (OBJ, STL, PLY, OFF, glTF/GLB), weld, validate, optionally repair; as the CLI's MESH "
        "argument with --repair / --weld-tolerance. OSError (FileNotFoundError, PermissionError, "
        "IsADirectoryError) for a file that cannot be read; InputError (a ValueError) for a mesh that is refused, "
        "with the CLI's message.");

  m.def(
      "info", [](const Mesh& mesh) { return json_loads(report::info_json(*mesh.loaded)); }, "mesh"_a,
      "info(mesh) -> dict\n\nTopology and checks: the object `gyrogauss info --json` prints (vertices, faces, "
      "edges, boundary_loops, components, euler_characteristic, genus, closed, area, edge lengths, bbox, "
      "findings, repairs, per_component).");

  m.def("generate", &generate, "surface"_a, "resolution"_a, "irregular"_a = false, "seed"_a = 1, "output"_a = "",
        "generate(surface, resolution, irregular=False, seed=1, output='') -> Mesh\n\n"
        "A mesh of an analytic surface ('sphere:R=1', 'torus:a=2,b=1', ...; CLI.md), as `gyrogauss generate`: "
        "resolution is the icosphere level for sphere / ellipsoid, else the segments along the longest "
        "direction. output: also write it (.obj, .ply or .vtk).");

  m.def("curvature", &curvature, "mesh"_a, "method"_a = "defect", "area"_a = "barycentric", "reference"_a = "",
        "jet_degree"_a = 4, "jet_rings"_a = 1, "jet_fitter"_a = "own",
        "curvature(mesh, method='defect', area='barycentric', reference='', jet_degree=4, jet_rings=1, "
        "jet_fitter='own') -> dict\n\n"
        "Discrete Gaussian curvature (docs/model.md section 3), as `gyrogauss curvature --json` plus the "
        "per-vertex arrays: angle_defect, boundary_turning, angle_sum, area (vertex areas A_v), K (= "
        "angle_defect / area, the jets' K for method='jet'), boundary (bool), face_area; gauss_bonnet "
        "{sum_angle_defect, sum_boundary_turning, euler_characteristic, two_pi_chi, residual}, components, "
        "K_min, K_max, total_area (the JSON's 'area'). method='jet' adds H, k1, k2 and 'jet'; reference "
        "(a surface spec) adds 'error' {max, l2, reference} and the arrays K_exact, K_error.");

  m.def("field_model", &field_model, "mesh"_a, "field"_a = "face", "reference"_a = "", "jet_degree"_a = 4,
        "jet_rings"_a = 1, "jet_fitter"_a = "own",
        "field_model(mesh, field='face', reference='', ...) -> dict\n\n"
        "The field the disk feels (docs/model.md section 4): face, linear, vertex, galerkin, jet or exact "
        "(needs reference). corner_values (m, 3) (the field at the corners of each face), face_mean (B_f), "
        "face_flux (Phi_f), vertex_values, vertex_measure, total_flux, total_vertex_measure, galerkin_residual.");

  m.def("holonomy", &holonomy, "mesh"_a, "vertex"_a = py::none(), "loop"_a = py::none(),
        "holonomy(mesh, vertex=None, loop=None) -> dict\n\n"
        "Holonomy of the discrete Levi-Civita connection around the one-ring of an interior vertex or around "
        "a closed loop of faces (a sequence of face indices, each sharing an edge with the next and the last "
        "with the first), as `gyrogauss holonomy --json`: holonomy in (-pi, pi], enclosed_angle_defect, "
        "unwrapped_holonomy, total_turning, encloses_disk, enclosed_vertices (count), faces; plus "
        "enclosed_vertex_indices and crossings (the halfedges crossed) as arrays.");

  m.def("transport", &transport, "mesh"_a, "faces"_a, "vector"_a,
        "transport(mesh, faces, vector) -> dict\n\n"
        "Parallel transport of a tangent vector along a path of faces (each sharing an edge with the next; "
        "docs/model.md section 5). vector is a 3D vector; its tangent part in faces[0] is carried (the normal "
        "component dropped). Returns vector (3D, in the plane of faces[-1]), start_vector (the tangent part "
        "carried), their 2D frame coordinates, rotation_angle (sum of the crossing rotations), faces, crossings.");

  m.def("simulate", &simulate, "mesh"_a, "position"_a, "velocity"_a, "mass"_a, "spin_momentum"_a,
        "time"_a = py::none(), "crossings"_a = py::none(), "field"_a = "face", "gravity"_a = py::none(),
        py::kw_only(), "axial_inertia"_a = 1.0, "reference"_a = "", "boundary"_a = "stop",
        "sample_dt"_a = py::none(), "geometry"_a = "mesh", "jet_degree"_a = 4, "jet_rings"_a = 1,
        "jet_fitter"_a = "own", "path"_a = true,
        "simulate(mesh, position, velocity, mass, spin_momentum, time=None, crossings=None, field='face', "
        "gravity=None, *, axial_inertia=1.0, reference='', boundary='stop', sample_dt=None, geometry='mesh', "
        "jet_degree=4, jet_rings=1, jet_fitter='own', path=True) -> dict\n\n"
        "The spinning disk (docs/model.md section 6), as `gyrogauss simulate --json`: exactly one of time and "
        "crossings; position is any point near the mesh (the start is its closest point), velocity is projected "
        "onto that face's plane, its length kept. Returns the JSON's keys (final {t, position, velocity, face, "
        "psi}, crossings, vertex_events, boundary_events, stop_reason, energy_initial, energy_final, "
        "max_relative_energy_error, start, holonomy, ...) and, with path=True, 'path': arrays t, positions "
        "(k, 3), faces, velocities (k, 3), psi, energy: the rows of the CLI's trajectory CSV (start, every "
        "crossing, every sample_dt, end; for geometry='smooth' every sample_dt, default time/1000).");

#ifdef GG_HAVE_SIMULATE_MANY
  add_simulate_many(m);
#endif

  m.def("compare", &compare, "surface"_a, "resolution"_a = py::none(), "irregular"_a = false, "seed"_a = 1,
        "field"_a = "face", "mass"_a = 1.0, "spin_momentum"_a = 1.0, "axial_inertia"_a = 1.0,
        "speed"_a = py::none(), "position"_a = py::none(), "velocity"_a = py::none(), "time"_a = 5.0,
        "samples"_a = "centroids", "flux_levels"_a = 2, "repair"_a = false, "weld_tolerance"_a = 0.0,
        "jet_degree"_a = 4, "jet_rings"_a = 1, "jet_fitter"_a = "own", "trajectories"_a = false,
        "compare(surface, resolution=None, irregular=False, seed=1, field='face', mass=1, spin_momentum=1, "
        "axial_inertia=1, speed=None, position=None, velocity=None, time=5, samples='centroids', flux_levels=2, "
        "..., trajectories=False) -> dict\n\n"
        "A mesh against its smooth surface, as `gyrogauss compare --json`: surface is a spec (with resolution) "
        "or a mesh file (against its reconstruction). field: one model, a comma list, or 'all'. "
        "trajectories=True adds mesh_path and smooth_path arrays to each entry of 'fields'.");

  m.def("converge", &converge, "surface"_a, "levels"_a, "start_level"_a = py::none(), "irregular"_a = false,
        "seed"_a = 1, "quantity"_a = "trajectory", "field"_a = "face", "geometry"_a = "mesh", "time"_a = 5.0,
        "mass"_a = 1.0, "spin_momentum"_a = 1.0, "speed"_a = py::none(), "position"_a = py::none(),
        "velocity"_a = py::none(), "repair"_a = false, "weld_tolerance"_a = 0.0, "jet_degree"_a = 4,
        "jet_rings"_a = 1, "jet_fitter"_a = "own",
        "converge(surface, levels, start_level=None, irregular=False, seed=1, quantity='trajectory', "
        "field='face', geometry='mesh', time=5, mass=1, spin_momentum=1, speed=None, position=None, "
        "velocity=None, ...) -> dict\n\n"
        "A refinement study, as `gyrogauss converge --json`: levels [{h, faces, error, observed_order, ...}], "
        "observed_order, models.");

  m.def("top", &top, "I1"_a, "I3"_a, "mass"_a, "length"_a, "gravity"_a, "omega3"_a, "theta0"_a, "time"_a,
        "resolution"_a, "phidot0"_a = 0.0, "thetadot0"_a = 0.0, "field"_a = "face", "geometry"_a = "mesh",
        "samples_per_period"_a = 400.0, "jet_degree"_a = 4, "jet_rings"_a = 1, "jet_fitter"_a = "own",
        "tracks"_a = false,
        "top(I1, I3, mass, length, gravity, omega3, theta0, time, resolution, phidot0=0, thetadot0=0, "
        "field='face', geometry='mesh', samples_per_period=400, ..., tracks=False) -> dict\n\n"
        "Lagrange's top as the disk on an icosphere of level `resolution`, as `gyrogauss top --json`: mesh, "
        "rigid_body, quadrature {theta_min, theta_max, nutation_period, mean_precession_rate}, disk, sample_dt. "
        "tracks=True adds 'tracks' {mesh, rigid_body, quadrature} of arrays t, theta, phi.");
}
