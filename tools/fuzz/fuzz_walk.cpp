// libFuzzer target for the walk (docs/model.md section 6). From the fuzz bytes: a small valid
// mesh, one of
//   - a generated surface (sphere, torus, cone, saddle, cylinder, plane; regular or
//     irregular) at a low resolution,
//   - the stress rings of tools/stress/stress_meshes.h (saddle pole, cone apex; 3..24
//     sectors, zigzag height, closed or open),
//   - a raw list of up to 12 vertices and 16 triangles, kept only if load_soup accepts it,
// optionally with slivers, needles and face splits added (kept only if load_soup still
// accepts the result); then a valid start (face, barycentric point, velocity, L, m,
// I_a, gravity, field model, boundary policy) and a walk of at most 2000 crossings (200 for
// linear / galerkin).
// Asserts (abort, so libFuzzer keeps the input): the walk ends with a stop reason, every
// sample is finite and in its face (walk_stress.h's tolerance), time never goes back,
// and the energy stays within the bound of walk_stress.h for face / vertex and for
// linear / galerkin. Bad input to the walk is an InputError, never a crash: such starts
// are skipped.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "../stress/walk_stress.h"
#include "core/error.h"
#include "mesh/load.h"
#include "surfaces/surface.h"

using namespace gg;
using namespace gg::stress;

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_walk: %s: %s\n", what, detail.c_str());
  std::abort();
}

double unit(FuzzedDataProvider& in) { return in.ConsumeProbability<double>(); }
// 10^x for x in [lo, hi].
double decade(FuzzedDataProvider& in, double lo, double hi) { return std::pow(10.0, lo + (hi - lo) * unit(in)); }

TriangleSoup build_soup(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0: {
      static const char* const specs[] = {"sphere:R=1",       "torus:a=1,b=0.4", "cone:r=1,h=1.5",
                                          "saddle:c=1,size=1", "cylinder:r=1,h=2", "plane:size=1"};
      const int which = in.ConsumeIntegralInRange<int>(0, 5);
      const bool sphere = which == 0;
      const int res = sphere ? in.ConsumeIntegralInRange<int>(0, 2) : in.ConsumeIntegralInRange<int>(3, 10);
      const bool irregular = in.ConsumeBool();
      const unsigned long long seed = in.ConsumeIntegral<std::uint16_t>();
      return generate_mesh(*parse_surface(specs[which]), {res, irregular, seed});
    }
    case 1: {
      const int n = in.ConsumeIntegralInRange<int>(3, 24);
      return saddle_cone(n, 0.8 * unit(in), in.ConsumeBool());
    }
    default: {
      TriangleSoup s;
      const int nv = in.ConsumeIntegralInRange<int>(3, 12), nt = in.ConsumeIntegralInRange<int>(1, 16);
      for (int i = 0; i < nv; ++i) {
        // Coordinates on a 1/64 grid in [-2, 2], and now and then a tiny offset: exact
        // coplanarities and near-degeneracies both come up.
        Vec3 p;
        for (int k = 0; k < 3; ++k) {
          p[k] = (in.ConsumeIntegralInRange<int>(0, 256) - 128) / 64.0;
          if (in.ConsumeBool()) p[k] += (in.ConsumeIntegralInRange<int>(-8, 8)) * 1e-9;
        }
        s.positions.push_back(p);
      }
      for (int t = 0; t < nt; ++t)
        s.triangles.push_back({in.ConsumeIntegralInRange<Index>(0, Index(nv - 1)),
                               in.ConsumeIntegralInRange<Index>(0, Index(nv - 1)),
                               in.ConsumeIntegralInRange<Index>(0, Index(nv - 1))});
      return s;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  HalfedgeMesh mesh;
  try {
    TriangleSoup soup = build_soup(in);
    if (in.ConsumeBool()) {
      Defects d;
      d.sliver_fraction = 0.5 * unit(in), d.needle_fraction = 0.5 * unit(in), d.split_fraction = 0.3 * unit(in);
      d.lift = in.ConsumeBool();
      add_defects(soup, d, in.ConsumeIntegral<std::uint16_t>());
    }
    // The loader's validation decides what a valid mesh is (the walk is only ever given
    // what load_soup accepts).
    mesh = load_soup(std::move(soup)).mesh;
  } catch (const InputError&) {
    return 0;
  } catch (const UsageError&) {
    return 0;
  }
  if (mesh.num_faces() == 0) return 0;
  bool closed = true;
  for (Index v = 0; v < mesh.num_vertices(); ++v) closed = closed && !mesh.is_boundary_vertex(v);

  StressMesh info{"fuzz", closed, {}};
  const std::size_t model = in.ConsumeIntegralInRange<std::size_t>(0, kAllModels.size() - 1);
  std::unique_ptr<Scene> sc;
  try {
    sc = std::make_unique<Scene>(std::move(info), std::move(mesh), model);
  } catch (const InputError&) {
    return 0;  // e.g. galerkin's mass matrix cannot be factorised
  }
  StartSpec spec;
  spec.face = in.ConsumeIntegralInRange<Index>(0, sc->mesh.num_faces() - 1);
  double b[3] = {unit(in), unit(in), unit(in)};
  if (in.ConsumeBool()) b[in.ConsumeIntegralInRange<int>(0, 2)] = 0;  // on an edge
  const double bs = b[0] + b[1] + b[2];
  if (!(bs > 0)) b[0] = 1;
  for (int i = 0; i < 3; ++i) spec.bary[i] = bs > 0 ? b[i] / bs : b[i];
  const double speed = decade(in, -3, 3);
  spec.velocity = std::polar(speed, 2 * std::numbers::pi * unit(in));
  spec.disk.mass = decade(in, -2, 2);
  spec.disk.axial_inertia = decade(in, -2, 2);
  const double B = sc->mean_abs_field[model] > 0 ? sc->mean_abs_field[model] : 1.0;
  // Cyclotron radius 1e-4 .. 1e6 median edges (1e-2 .. for the ODE models, whose cost
  // grows with the turns per face), either sign, or no spin.
  const bool exact = exact_energy(kAllModels[model]);
  if (in.ConsumeBool())
    spec.disk.spin_momentum = (in.ConsumeBool() ? -1 : 1) * spec.disk.mass * speed /
                              (decade(in, exact ? -4 : -2, 6) * sc->median_edge * B);
  if (in.ConsumeBool()) {
    const double z = 2 * unit(in) - 1, phi = 2 * std::numbers::pi * unit(in), rho = std::sqrt(1 - z * z);
    spec.gravity = speed * speed / (sc->median_edge * decade(in, -2, 3)) * Vec3{rho * std::cos(phi), rho * std::sin(phi), z};
  }
  spec.boundary = in.ConsumeBool() ? BoundaryPolicy::reflect : BoundaryPolicy::stop;
  const std::uint64_t crossings = in.ConsumeIntegralInRange<std::uint64_t>(1, exact ? 2000 : 200);

  InvariantSink sink;
  StartOutcome o;
  try {
    o = run_start(*sc, model, spec, crossings, sink);
  } catch (const InputError&) {
    return 0;
  }
  // A non-expected stop reason on these small meshes is reported by run_start too; the
  // safety stops (stalled, crossing_cap) are findings as well.
  if (!o.failure.empty()) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s model %s L %.17g m %.17g g (%.17g %.17g %.17g) %s face %u bary (%.17g %.17g %.17g) v (%.17g %.17g), %s after %llu crossings",
                  o.failure.c_str(), to_string(kAllModels[model]), spec.disk.spin_momentum, spec.disk.mass,
                  spec.gravity.x, spec.gravity.y, spec.gravity.z, to_string(spec.boundary), spec.face, spec.bary[0],
                  spec.bary[1], spec.bary[2], spec.velocity.real(), spec.velocity.imag(),
                  to_string(o.result.stop_reason), static_cast<unsigned long long>(o.result.crossings));
    fail("invariant", buf);
  }
  return 0;
}
