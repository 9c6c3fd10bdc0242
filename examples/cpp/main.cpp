// The shortest gyrogauss program: load a mesh, its curvature, one spinning disk walking
// across it, then a thousand disks at once. Build: see CMakeLists.txt next to this file.
#include <cstdio>
#include <exception>
#include <vector>

#include <gyrogauss/gyrogauss.h>

int main(int argc, char** argv) try {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MESH (.obj .off .ply .stl ...)\n", argv[0]);
    return 2;
  }
  // Import, weld, validate, halfedges: throws gg::InputError with the reason if refused.
  const gg::LoadedMesh m = gg::load_mesh(argv[1]);
  const gg::HalfedgeMesh& mesh = m.mesh;

  // Angle-defect curvature and the Gauss-Bonnet balance.
  const gg::Curvature K = gg::compute_curvature(mesh);
  std::printf("%u vertices, %u faces; sum of angle defects %.12g = 2 pi chi %.12g (chi %ld)\n",
              mesh.num_vertices(), mesh.num_faces(), K.total.sum_angle_defect, K.total.two_pi_chi,
              K.total.euler_characteristic);

  // A disk of mass 1 and spin momentum L = 2 in the face field model (B = K per face).
  const gg::FieldModel field = gg::FieldModel::build(mesh, gg::FieldModelKind::face);
  const gg::WalkSurface surface = gg::WalkSurface::build(mesh, field, {.mass = 1, .spin_momentum = 2}, {});
  gg::WalkLimits limits;
  limits.max_time = 5;
  const gg::Vec3 p0 = mesh.position(0), v0{0.3, 1, 0.2};
  const gg::WalkResult r = gg::walk(surface, gg::start_state(surface, p0, v0), limits, gg::WalkOptions{});
  const gg::Vec3 x = surface.position_3d(r.final);
  std::printf("one disk: t = %g at (%.6f, %.6f, %.6f), face %u, %llu crossings, psi = %.6f, stop: %s\n",
              r.final.t, x.x, x.y, x.z, r.final.face, (unsigned long long)r.crossings, r.final.psi,
              gg::to_string(r.stop_reason));

  // 1000 disks from the first 1000 vertices (cycled), on all cores; one result per disk.
  std::vector<gg::Vec3> positions, velocities;
  for (int i = 0; i < 1000; ++i) {
    positions.push_back(mesh.position(gg::Index(i) % mesh.num_vertices()));
    velocities.push_back(v0);
  }
  const std::vector<gg::DiskResult> many = gg::simulate_many(surface, positions, velocities, limits, {});
  unsigned long long crossings = 0;
  for (const gg::DiskResult& d : many) crossings += d.crossings;
  std::printf("%zu disks: %llu crossings in all; disk 0 ends in face %u as the single walk did: %s\n",
              many.size(), crossings, many[0].face, many[0].face == r.final.face ? "yes" : "no");
  return many[0].face == r.final.face ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
