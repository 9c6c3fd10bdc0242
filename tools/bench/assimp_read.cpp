// The baseline of tools/bench/import_vs_assimp.sh (issue 16): a program that only reads
// a mesh file with assimp, ReadFile(aiProcess_Triangulate | aiProcess_ValidateDataStructure),
// and prints the number of faces and vertices it got. No welding, no validation of our
// own. Built with the benchmarks (tools/bench/CMakeLists.txt).
//   assimp_read FILE
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: assimp_read FILE\n");
    return 2;
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(argv[1], aiProcess_Triangulate | aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    std::fprintf(stderr, "assimp_read: %s\n", importer.GetErrorString());
    return 1;
  }
  unsigned long faces = 0, vertices = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    faces += scene->mMeshes[m]->mNumFaces;
    vertices += scene->mMeshes[m]->mNumVertices;
  }
  std::printf("%lu faces, %lu vertices\n", faces, vertices);
  return 0;
}
