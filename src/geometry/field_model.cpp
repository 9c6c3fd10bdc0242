#include "geometry/field_model.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "geometry/compensated_sum.h"
#include "geometry/curvature.h"
#include "geometry/vertex_angle_accumulator.h"
#include "io/huge_pages.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace gg {

namespace {

// k solving M k = mu over the vertices with positive area (the others get k = 0: an
// isolated vertex has an empty row). docs/model.md section 4, galerkin.
std::vector<double> solve_p1_projection(const HalfedgeMesh& mesh, const std::vector<double>& face_area,
                                        const std::vector<double>& vertex_area, std::span<const double> mu) {
  const Index nv = mesh.num_vertices();
  std::vector<int> row(nv, -1);
  int n = 0;
  for (Index v = 0; v < nv; ++v)
    if (vertex_area[v] > 0) row[v] = n++;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(9 * std::size_t(mesh.num_faces()));
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangle(f);
    const double a = face_area[f];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int ri = row[t[i]], rj = row[t[j]];
        if (ri >= 0 && rj >= 0) triplets.emplace_back(ri, rj, i == j ? a / 6 : a / 12);
      }
  }
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::VectorXd rhs(n);
  for (Index v = 0; v < nv; ++v)
    if (row[v] >= 0) rhs[row[v]] = mu[v];
  std::vector<double> k(nv, 0.0);
  if (n == 0) return k;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(m);
  if (ldlt.info() != Eigen::Success)
    throw InputError("galerkin field: the P1 mass matrix could not be factorised");
  const Eigen::VectorXd x = ldlt.solve(rhs);
  if (ldlt.info() != Eigen::Success || !x.allFinite())
    throw InputError("galerkin field: solving M k = Theta failed");
  for (Index v = 0; v < nv; ++v)
    if (row[v] >= 0) k[v] = x[row[v]];
  return k;
}

}  // namespace

std::vector<FieldModelKind> parse_field_model_kinds(const std::string& name) {
  if (name == "all")
    return {FieldModelKind::face, FieldModelKind::linear, FieldModelKind::vertex, FieldModelKind::galerkin};
  return {parse_field_model_kind(name)};
}

std::vector<FieldModelKind> parse_field_list(const std::string& text, bool analytic_surface) {
  std::vector<FieldModelKind> kinds;
  if (text == "all") {
    kinds = parse_field_model_kinds("all");
    kinds.push_back(FieldModelKind::jet);
    if (analytic_surface) kinds.push_back(FieldModelKind::exact);
    return kinds;
  }
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const FieldModelKind k = parse_field_model_kind(text.substr(start, comma == std::string::npos ? comma : comma - start));
    if (k == FieldModelKind::exact && !analytic_surface)
      throw UsageError("--field exact needs an analytic surface; the smooth side of a mesh file is its "
                       "reconstruction, whose field model is jet");
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return kinds;
}

FieldModelKind parse_field_model_kind(const std::string& name) {
  if (name == "face") return FieldModelKind::face;
  if (name == "linear") return FieldModelKind::linear;
  if (name == "vertex") return FieldModelKind::vertex;
  if (name == "galerkin") return FieldModelKind::galerkin;
  if (name == "jet") return FieldModelKind::jet;
  if (name == "exact") return FieldModelKind::exact;
  throw UsageError("unknown field model '" + name + "' (expected face, linear, vertex, galerkin, jet or exact)");
}

bool needs_surface(FieldModelKind kind) { return kind == FieldModelKind::jet || kind == FieldModelKind::exact; }

const char* to_string(FieldModelKind kind) {
  switch (kind) {
    case FieldModelKind::face: return "face";
    case FieldModelKind::linear: return "linear";
    case FieldModelKind::vertex: return "vertex";
    case FieldModelKind::galerkin: return "galerkin";
    case FieldModelKind::jet: return "jet";
    case FieldModelKind::exact: return "exact";
  }
  return "face";
}

std::vector<double> apply_p1_mass_matrix(const HalfedgeMesh& mesh, std::span<const double> x) {
  std::vector<double> y(mesh.num_vertices(), 0.0);
  const auto pos = mesh.positions();
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangle(f);
    const double a = 0.5 * norm(cross(pos[t[1]] - pos[t[0]], pos[t[2]] - pos[t[0]]));
    const double s = x[t[0]] + x[t[1]] + x[t[2]];
    // (M x)_i over this face = A/12 (2 x_i + x_j + x_k) = A/12 (x_i + s)
    for (int i = 0; i < 3; ++i) y[t[i]] += a / 12 * (x[t[i]] + s);
  }
  return y;
}

std::vector<double> FieldModel::corner_values() const {
  if (!constant_in_face()) return {values_.begin(), values_.end()};
  std::vector<double> out(3 * values_.size());
  for (std::size_t f = 0; f < values_.size(); ++f) out[3 * f] = out[3 * f + 1] = out[3 * f + 2] = values_[f];
  return out;
}

void FieldModel::throw_values_only(const char* what) {
  throw std::logic_error(std::string("FieldModel::") + what +
                         ": the model was built with FieldArrays::values (values and totals only)");
}

void FieldModel::keep_values_only() {
  const std::size_t freed =
      sizeof(double) * (face_flux_.capacity() + vertex_measure_.capacity() + vertex_values_.capacity());
  decltype(face_flux_)().swap(face_flux_);
  std::vector<double>().swap(vertex_measure_);
  std::vector<double>().swap(vertex_values_);
  arrays_ = FieldArrays::values;
  release_freed_memory(freed);  // before the caller's next big arrays (the walk's records)
}

FieldModel FieldModel::from_face_flux(const HalfedgeMesh& mesh, FieldModelKind kind, std::vector<double> flux,
                                      FieldArrays arrays) {
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (flux.size() != nf) throw InputError("field model: one flux per face expected");
  FieldModel fm;
  fm.kind_ = kind;
  fm.values_.assign(nf, 0.0);  // constant in each face: one value per face
  fm.vertex_measure_.assign(nv, 0.0);
  fm.vertex_values_.assign(nv, 0.0);
  std::vector<double> vertex_area(nv, 0.0);
  const auto pos = mesh.positions();
  for (Index f = 0; f < nf; ++f) {
    if (!std::isfinite(flux[f])) throw InputError("field model " + std::string(to_string(kind)) + ": face " +
                                                  std::to_string(f) + " has a non-finite flux");
    const Triangle& t = mesh.triangle(f);
    const double a = 0.5 * norm(cross(pos[t[1]] - pos[t[0]], pos[t[2]] - pos[t[0]]));
    const double b = a > 0 ? flux[f] / a : 0.0;
    fm.values_[f] = b;
    for (int i = 0; i < 3; ++i) {
      fm.vertex_measure_[t[i]] += flux[f] / 3;
      fm.vertex_values_[t[i]] += a * b;
      vertex_area[t[i]] += a;
    }
  }
  for (Index v = 0; v < nv; ++v)
    if (vertex_area[v] > 0) fm.vertex_values_[v] /= vertex_area[v];
  fm.face_flux_.assign(flux.begin(), flux.end());
  fm.total_flux_ = compensated_total(fm.face_flux_);
  fm.total_vertex_measure_ = compensated_total(fm.vertex_measure_);
  if (arrays == FieldArrays::values) fm.keep_values_only();
  return fm;
}

FieldModel FieldModel::build(const HalfedgeMesh& mesh, FieldModelKind kind, FieldArrays arrays) {
  if (needs_surface(kind))
    throw InputError(std::string("field model ") + to_string(kind) +
                     " is built from a surface (the reconstruction or --reference), not from the mesh alone");
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  FieldModel fm;
  fm.kind_ = kind;
  if (kind == FieldModelKind::vertex) {  // all curvature at the vertices
    fm.values_.assign(nf, 0.0);
    if (arrays == FieldArrays::values) {
      fm.arrays_ = FieldArrays::values;  // the zero arrays are not made
    } else {
      fm.face_flux_.assign(nf, 0.0);
      fm.vertex_measure_.assign(nv, 0.0);
      fm.vertex_values_.assign(nv, 0.0);
    }
    return fm;
  }

  // Every big array is reserved and advised for huge pages before its first write: on
  // the project's VM, first-touching fresh memory page by page costs more than the
  // arithmetic (io/huge_pages.h).
  AngleDefectAndArea base;
  reserve_huge(base.face_area, nf);
  reserve_huge(base.angle_sum, nv);
  reserve_huge(base.angle_defect, nv);
  reserve_huge(base.boundary_turning, nv);
  reserve_huge(base.barycentric_area, nv);
  compute_angle_defect_and_area(mesh, base);
  // Barycentric K_v, extrapolated at the boundary (docs/model.md sections 3, 4).
  std::vector<double> k = curvature_density(mesh, base.boundary, base.angle_defect, base.barycentric_area);
  reserve_huge(fm.vertex_measure_, nv);
  for (Index v = 0; v < nv; ++v)
    fm.vertex_measure_.push_back(base.boundary[v] ? k[v] * base.barycentric_area[v] : base.angle_defect[v]);
  fm.total_vertex_measure_ = compensated_total(fm.vertex_measure_);

  if (kind == FieldModelKind::galerkin) {
    fm.vertex_values_ = solve_p1_projection(mesh, base.face_area, base.barycentric_area, fm.vertex_measure_);
    const std::vector<double> mk = apply_p1_mass_matrix(mesh, fm.vertex_values_);
    for (Index v = 0; v < nv; ++v)
      fm.galerkin_residual_ = std::max(fm.galerkin_residual_, std::abs(mk[v] - fm.vertex_measure_[v]));
  } else {
    fm.vertex_values_ = std::move(k);
  }
  const bool per_face = fm.constant_in_face();  // face: one value per face
  const std::size_t per = per_face ? 1 : 3;
  fm.values_.reserve(per * nf);
  advise_huge_pages(fm.values_.data(), fm.values_.capacity() * sizeof(double));
  fm.values_.resize(per * nf);  // no fill: every value is written below
  fm.face_flux_.reserve(nf);
  advise_huge_pages(fm.face_flux_.data(), fm.face_flux_.capacity() * sizeof(double));
  fm.face_flux_.resize(nf);
  // Each face writes only its own values: any split into blocks gives the same bits.
  const double* const vertex_values = fm.vertex_values_.data();
  const double* const face_area = base.face_area.data();
  double* const values = fm.values_.data();
  double* const face_flux = fm.face_flux_.data();
  const Triangle* const tris = mesh.triangles().data();
  tbb::parallel_for(tbb::blocked_range<Index>(0, nf, 16384), [&](const tbb::blocked_range<Index>& r) {
    for (Index f = r.begin(); f < r.end(); ++f) {
      const Triangle& t = tris[f];
      double c[3];
      for (int i = 0; i < 3; ++i) c[i] = vertex_values[t[i]];
      if (per_face) {
        const double b = (c[0] + c[1] + c[2]) / 3.0;  // B_f = Phi_f / A_f
        c[0] = c[1] = c[2] = b;
        values[f] = b;
      } else {
        for (int i = 0; i < 3; ++i) values[3 * std::size_t(f) + i] = c[i];
      }
      face_flux[f] = face_area[f] * ((c[0] + c[1] + c[2]) / 3.0);  // A_f * face_mean(f)
    }
  });
  fm.total_flux_ = compensated_total(fm.face_flux_);
  const std::size_t freed = sizeof(double) * (base.face_area.capacity() + base.angle_sum.capacity() +
                                              base.angle_defect.capacity() + base.boundary_turning.capacity() +
                                              base.barycentric_area.capacity()) +
                            sizeof(VertexAccumulator) * std::size_t(nv);  // and compute_angle_defect_and_area's
  base = AngleDefectAndArea{};
  if (arrays == FieldArrays::values) {
    fm.keep_values_only();  // which trims the heap after all of it
  } else {
    release_freed_memory(freed);  // before the caller's next big arrays (the walk's records)
  }
  return fm;
}

}  // namespace gg
