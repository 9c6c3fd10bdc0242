// import_mesh: checks the path, reads the file into memory and hands it to the reader of
// its format (io/readers.h). OBJ, OFF, PLY and STL are read by strict readers of ours
// (see each read_*.cpp for what assimp 5.2 gets wrong); glTF 2 goes through assimp.
#include "io/import.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <system_error>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "io/huge_pages.h"
#include "io/readers.h"

namespace gg {
namespace io_detail {
namespace {

aiMatrix4x4 node_transform_of(const aiNode* node) {
  aiMatrix4x4 m;  // identity
  for (; node != nullptr; node = node->mParent) m = node->mTransformation * m;
  return m;
}

void append_mesh(const aiMesh* mesh, const aiMatrix4x4& transform, ImportResult& out,
                 std::size_t& non_triangles) {
  auto& positions = out.soup.positions;
  auto& triangles = out.soup.triangles;
  const Index base = Index(positions.size());
  for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
    const aiVector3D p = transform * mesh->mVertices[v];
    positions.push_back(Vec3{p.x, p.y, p.z});
  }
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    const aiFace& face = mesh->mFaces[f];
    if (face.mNumIndices != 3) {
      ++non_triangles;
      continue;
    }
    triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
  }
}

}  // namespace

// glTF 2 through assimp. The node hierarchy's transforms are applied (that is where the
// file puts its meshes), and a mesh referenced by several nodes appears once per node.
// Points and lines are dropped with a warning. No JoinIdenticalVertices: welding is ours.
void read_gltf_assimp(const std::filesystem::path& path, ImportResult& out) {
  out.format = "gltf";
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_ValidateDataStructure);
  if (scene == nullptr) throw InputError(std::string("cannot read glTF: ") + importer.GetErrorString());
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) throw InputError("incomplete glTF scene (no usable meshes)");
  if (scene->mNumMeshes == 0) throw InputError("no triangles: the file has no meshes");
  std::size_t non_triangles = 0, instances = 0;
  // Depth-first over the nodes, meshes in the order the nodes list them.
  std::vector<const aiNode*> stack;
  if (scene->mRootNode != nullptr) stack.push_back(scene->mRootNode);
  while (!stack.empty()) {
    const aiNode* node = stack.back();
    stack.pop_back();
    const aiMatrix4x4 transform = node_transform_of(node);
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      if (node->mMeshes[i] >= scene->mNumMeshes) throw InputError("a node refers to a missing mesh");
      append_mesh(scene->mMeshes[node->mMeshes[i]], transform, out, non_triangles);
      ++instances;
    }
    for (unsigned c = node->mNumChildren; c-- > 0;) stack.push_back(node->mChildren[c]);
  }
  if (instances == 0)  // no scene graph: the meshes as stored
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
      append_mesh(scene->mMeshes[m], aiMatrix4x4(), out, non_triangles), ++instances;
    }
  out.meshes_merged = instances;
  if (non_triangles > 0)
    out.warnings.push_back(std::to_string(non_triangles) + " point and line primitives dropped");
}

}  // namespace io_detail

const std::vector<std::string>& supported_extensions() {
  static const std::vector<std::string> kExtensions = {".obj", ".off", ".ply", ".stl", ".gltf", ".glb"};
  return kExtensions;
}

namespace {

std::string supported_list() {
  std::string s;
  for (const std::string& e : supported_extensions()) s += (s.empty() ? "" : ", ") + e;
  return s;
}

// The whole file in one buffer: fresh anonymous memory advised for huge pages (see
// io/huge_pages.h), not zero-filled first. read(2), not mmap of the file: a file that
// shrinks while mapped would be a SIGBUS, a short read is a clear error.
struct FileBytes {
  std::unique_ptr<char[]> data;  // not value-initialised: untouched until fread fills it
  std::size_t size = 0;
  std::string_view view() const { return {data.get(), size}; }
};

FileBytes read_whole_file(const std::filesystem::path& path, std::uintmax_t size) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw InputError(std::string("cannot open the file for reading: ") + std::strerror(errno));
  FileBytes bytes{std::make_unique_for_overwrite<char[]>(std::size_t(size)), std::size_t(size)};
  advise_huge_pages(bytes.data.get(), bytes.size);
  const std::size_t got = std::fread(bytes.data.get(), 1, bytes.size, file.get());
  if (got != bytes.size)
    throw InputError("read error: got " + std::to_string(got) + " of " + std::to_string(bytes.size) +
                     " bytes (the file changed while being read?)");
  return bytes;
}

ImportResult import_checked(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError("no such file");
  if (std::filesystem::is_directory(status)) throw InputError("is a directory, not a mesh file");
  if (!std::filesystem::is_regular_file(status)) throw InputError("not a regular file");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  const auto& known = supported_extensions();
  if (std::find(known.begin(), known.end(), ext) == known.end())
    throw InputError("unknown mesh format " + (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") +
                     "; supported: " + supported_list());
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError("cannot read the file size: " + ec.message());
  if (size == 0) throw InputError("empty file");

  ImportResult result;
  if (ext == ".gltf" || ext == ".glb") {
    io_detail::read_gltf_assimp(path, result);
  } else {
    const FileBytes bytes = read_whole_file(path, size);
    const std::string_view data = bytes.view();
    if (ext == ".obj") io_detail::read_obj(data, result);
    else if (ext == ".off") io_detail::read_off(data, result);
    else if (ext == ".ply") io_detail::read_ply(data, result);
    else io_detail::read_stl(data, result);
  }
  if (result.soup.triangles.empty()) throw InputError("no triangles in the file");
  if (result.soup.positions.size() >= std::size_t(kInvalidIndex))
    throw InputError("too many vertices: " + std::to_string(result.soup.positions.size()));
  return result;
}

}  // namespace

ImportResult import_mesh(const std::filesystem::path& path) {
  try {
    return import_checked(path);
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw InputError(path.string() + ": out of memory while reading");
  }
}

}  // namespace gg
