// import_mesh: checks the path, reads the file into memory and hands it to the reader of
// its format (io/readers.h); import_mesh_bytes starts at the bytes. OBJ, OFF, PLY and STL
// are read by strict readers of ours (see each read_*.cpp for what assimp 5.2 gets
// wrong); glTF 2 goes through assimp, from memory, in a child process (io/contained.h).
//
// Which imports run contained (decision): only glTF/GLB, the formats read by assimp.
// Assimp is third-party code, not built with our sanitizers, that crashes on bad files
// (see read_*.cpp; a skinned glTF without inverseBindMatrices is a null dereference in
// 5.2.5, tests/test_import_contained.cpp); a crash there must not take the program down.
// Our own readers are not contained: they are small, bounds-checked and fuzzed under
// ASan/UBSan (tools/fuzz), a crash in them is a bug of ours to fix rather than to hide,
// and containment costs them a fork, the child's writes into fresh and copy-on-write
// pages, handing back the soup through a pipe and the child's exit. Measured with
// tools/fuzz/bench_contained.sh (one import per fresh process, median of 7, 2-core VM,
// moderately loaded) at 1.3M faces: PLY 224 ms in process against 314 ms contained
// (1.40x, +90 ms; under heavy load 578 against 1064 ms); GLB 647 against 801 ms (1.24x,
// +154 ms). For glTF that buys surviving assimp's crashes; for our readers nothing.

#include "io/import.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdint>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <system_error>

#include <assimp/BaseImporter.h>
#include <assimp/DefaultIOSystem.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/Importer.hpp>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <nlohmann/json.hpp>

#include "io/contained.h"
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
  if (mesh->mNumVertices > 0 && mesh->mVertices == nullptr) throw InputError("a glTF mesh without positions");
  if (positions.size() + mesh->mNumVertices >= std::size_t(kInvalidIndex))
    throw InputError("too many vertices: more than " + std::to_string(kInvalidIndex - 1));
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
    for (unsigned k = 0; k < 3; ++k)
      if (face.mIndices[k] >= mesh->mNumVertices) throw InputError("a glTF face index is out of range");
    triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
  }
}

// The files a .gltf refers to (buffers, images), for assimp: relative to the directory
// of the file being read, or none at all when there is no file (bytes from memory).
class BesideFileIOSystem : public Assimp::DefaultIOSystem {
 public:
  explicit BesideFileIOSystem(const std::filesystem::path* dir) : dir_(dir ? *dir : std::filesystem::path()), has_dir_(dir) {}
  bool Exists(const char* name) const override {
    return has_dir_ && name != nullptr && DefaultIOSystem::Exists(resolve(name).c_str());
  }
  Assimp::IOStream* Open(const char* name, const char* mode = "rb") override {
    if (!has_dir_ || name == nullptr || mode == nullptr || std::strchr(mode, 'r') == nullptr ||
        std::strpbrk(mode, "wa+") != nullptr)
      return nullptr;
    return DefaultIOSystem::Open(resolve(name).c_str(), mode);
  }

 private:
  std::string resolve(const char* name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
  bool has_dir_;
};

// Leaves `importer` with assimp's glTF importers only (those whose extension list has
// "gltf": glTF 2, and glTF 1 as before). When they refuse a file, assimp otherwise hands
// the bytes to every other importer it has, whatever the extension: fuzz_gltf found a
// 969-byte .glb on which those took 26 s and 4 GB before "No suitable reader found", and
// a 683-byte one that the MMD importer claimed. UnregisterLoader does not delete the
// importer object (the Importer would have at its destruction): we do.
void keep_only_gltf_importers(Assimp::Importer& importer) {
  std::vector<Assimp::BaseImporter*> others;
  for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
    const aiImporterDesc* desc = importer.GetImporterInfo(i);
    std::string_view extensions = desc && desc->mFileExtensions ? desc->mFileExtensions : "";
    bool gltf = false;
    for (std::string_view word = next_token(extensions); !word.empty(); word = next_token(extensions))
      gltf = gltf || word == "gltf";
    if (!gltf) others.push_back(importer.GetImporter(i));
  }
  for (Assimp::BaseImporter* other : others)
    if (other != nullptr && importer.UnregisterLoader(other) == aiReturn_SUCCESS) delete other;
}

std::uint32_t u32_le(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
  return v;
}

// The GLB container, checked before assimp sees it: assimp 5.2 allocates whatever the
// chunk headers claim before reading (fuzz_gltf: a 969-byte file whose JSON chunk claims
// 4.29e9 bytes took 17 s and 4 GB before being refused). Version 2: a 12-byte header
// (magic, version, total length), then chunks of (length, type, data); the first is
// JSON. Version 1 (assimp's glTF 1 importer): header, then (content length, format).
void check_glb_container(std::string_view data) {
  if (data.size() < 20) throw InputError("cannot read glTF: truncated GLB: " + std::to_string(data.size()) + " bytes (20 at least)");
  if (data.substr(0, 4) != "glTF") throw InputError("cannot read glTF: not a GLB file: it does not start with 'glTF'");
  const std::uint32_t version = u32_le(data.data() + 4), length = u32_le(data.data() + 8);
  if (version != 1 && version != 2) throw InputError("cannot read glTF: GLB version " + std::to_string(version) + " (2 expected)");
  if (length > data.size() || length < 20)
    throw InputError("cannot read glTF: truncated or corrupt GLB: the header says " + std::to_string(length) + " bytes, the file has " +
                     std::to_string(data.size()));
  const std::uint32_t first = u32_le(data.data() + 12);
  if (version == 1) {
    if (std::uint64_t(first) + 20 > length) throw InputError("cannot read glTF: corrupt GLB: the JSON content runs past the file");
    return;
  }
  if (data.substr(16, 4) != "JSON") throw InputError("cannot read glTF: corrupt GLB: the first chunk is not JSON");
  for (std::uint64_t at = 12; at < length;) {
    if (at + 8 > length) throw InputError("cannot read glTF: corrupt GLB: a chunk header runs past the end");
    const std::uint64_t chunk = u32_le(data.data() + at);
    if (at + 8 + chunk > length)
      throw InputError("cannot read glTF: corrupt GLB: a chunk of " + std::to_string(chunk) + " bytes runs past the end");
    at += 8 + chunk;
  }
}

}  // namespace

// assimp's glTF importer drops faces whose indices are out of range and only says so in
// a log warning ("Some faces had out-of-range indices. Those faces were dropped."). A
// silently smaller mesh is a wrong answer: while it reads, a logger of ours listens for
// that warning and the file is refused. assimp's logger is a process-wide singleton; we
// are its only user (single-threaded, and glTF is read in a child process anyway).
class AssimpWarnings {
 public:
  AssimpWarnings() {
    Assimp::DefaultLogger::create(nullptr, Assimp::Logger::NORMAL, 0);
    Assimp::DefaultLogger::get()->attachStream(new Listener(this), Assimp::Logger::Warn);  // the logger owns it
  }
  ~AssimpWarnings() { Assimp::DefaultLogger::kill(); }
  AssimpWarnings(const AssimpWarnings&) = delete;
  AssimpWarnings& operator=(const AssimpWarnings&) = delete;
  bool dropped_faces = false;

 private:
  struct Listener final : Assimp::LogStream {
    explicit Listener(AssimpWarnings* o) : owner(o) {}
    void write(const char* message) override {
      if (std::strstr(message, "out-of-range indices") != nullptr) owner->dropped_faces = true;
    }
    AssimpWarnings* owner;
  };
};

// glTF 2 through assimp, from the bytes in memory. The node hierarchy's transforms are
// applied (that is where the file puts its meshes), and a mesh referenced by several
// nodes appears once per node. Points and lines are dropped with a warning. No
// JoinIdenticalVertices: welding is ours.
void read_gltf_assimp(std::string_view data, bool binary, const std::filesystem::path* dir, ImportResult& out) {
  out.format = "gltf";
  if (binary) check_glb_container(data);
  else {
    // assimp says only "No suitable reader found" for text that is not JSON. accept() is
    // one pass without a document; the position of the error is looked up only on failure.
    if (!nlohmann::json::accept(data.begin(), data.end())) {
      try {
        [[maybe_unused]] const nlohmann::json parsed = nlohmann::json::parse(data.begin(), data.end());
      } catch (const nlohmann::json::parse_error& e) {
        throw InputError("cannot read glTF: not valid JSON at byte " + std::to_string(e.byte));
      } catch (const nlohmann::json::out_of_range&) {  // found by fuzz_gltf: 7.69E7954489891...
        throw InputError("cannot read glTF: a number beyond the range of double");
      } catch (const nlohmann::json::exception& e) {
        throw InputError(std::string("cannot read glTF: not valid JSON (") + e.what() + ")");
      }
      throw InputError("cannot read glTF: not valid JSON");
    }
  }
  Assimp::Importer importer;
  importer.SetIOHandler(new BesideFileIOSystem(dir));  // the importer owns it
  keep_only_gltf_importers(importer);
  AssimpWarnings warnings;
  const aiScene* scene = importer.ReadFileFromMemory(data.data(), data.size(),
                                                     aiProcess_Triangulate | aiProcess_ValidateDataStructure,
                                                     binary ? "glb" : "gltf");
  if (warnings.dropped_faces)
    throw InputError("cannot read glTF: index out of range (triangles that refer to vertices their primitive does not have)");
  if (scene == nullptr) {
    // assimp names the buffer by its placeholder file name: say "the file" instead.
    std::string message = importer.GetErrorString();
    const std::string placeholder = std::string(AI_MEMORYIO_MAGIC_FILENAME) + (binary ? ".glb" : ".gltf");
    for (std::size_t at; (at = message.find(placeholder)) != std::string::npos;)
      message.replace(at, placeholder.size(), "the file");
    throw InputError("cannot read glTF: " + message);
  }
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

std::string lower_extension(std::string_view ext) {
  std::string e(ext);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (!e.empty() && e.front() != '.') e = "." + e;  // (not insert: GCC 12's false -Wrestrict)
  return e;
}

void check_extension(const std::string& ext) {
  const auto& known = supported_extensions();
  if (std::find(known.begin(), known.end(), ext) == known.end())
    throw InputError("unknown mesh format " + (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") +
                     "; supported: " + supported_list());
}

bool is_gltf(const std::string& ext) { return ext == ".gltf" || ext == ".glb"; }

// The one path from bytes to an ImportResult, for files and for memory. `dir` is the
// directory of the file (for a .gltf's external buffers), null for bytes from memory.
// With `vertices_read` given, a binary STL is welded while read (import_mesh_welding).
ImportResult import_data(std::string_view data, const std::string& ext, const std::filesystem::path* dir,
                         std::size_t* vertices_read = nullptr) {
  if (data.empty()) throw InputError("empty file");
  ImportResult result;
  if (ext == ".obj") io_detail::read_obj(data, result);
  else if (ext == ".off") io_detail::read_off(data, result);
  else if (ext == ".ply") io_detail::read_ply(data, result);
  else if (ext == ".stl") io_detail::read_stl(data, result, vertices_read != nullptr, vertices_read);
  else io_detail::read_gltf_assimp(data, ext == ".glb", dir, result);
  if (result.soup.triangles.empty()) throw InputError("no triangles in the file");
  if (result.soup.positions.size() >= std::size_t(kInvalidIndex))
    throw InputError("too many vertices: " + std::to_string(result.soup.positions.size()));
  return result;
}

ImportResult import_checked(const std::filesystem::path& path, std::size_t* vertices_read = nullptr) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError("no such file");
  if (std::filesystem::is_directory(status)) throw InputError("is a directory, not a mesh file");
  if (!std::filesystem::is_regular_file(status)) throw InputError("not a regular file");
  const std::string ext = path.extension().empty() ? std::string() : lower_extension(path.extension().string());
  check_extension(ext);
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError("cannot read the file size: " + ec.message());
  if (size == 0) throw InputError("empty file");

  ImportResult result;
  {
    const FileBytes bytes = read_whole_file(path, size);
    if (!is_gltf(ext)) {
      result = import_data(bytes.view(), ext, nullptr, vertices_read);
    } else {
      // assimp, on a file from anywhere: in a child process (see the decision at the top).
      const std::filesystem::path dir = path.parent_path();
      result = run_contained(path.string(), [&] { return import_data(bytes.view(), ext, &dir); });
      // The child checked these already; a result from another process is checked again.
      if (result.soup.triangles.empty()) throw InputError("no triangles in the file");
      if (result.soup.positions.size() >= std::size_t(kInvalidIndex))
        throw InputError("too many vertices: " + std::to_string(result.soup.positions.size()));
    }
  }  // the file's bytes are freed here, before the caller welds and validates
  return result;
}

}  // namespace

ImportResult import_mesh(const std::filesystem::path& path) {
  try {
    return import_checked(path);
  } catch (const ImporterCrash&) {
    throw;  // names the file already
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw InputError(path.string() + ": out of memory while reading");
  }
}

ImportResult import_mesh_welding(const std::filesystem::path& path, std::size_t& vertices_read) {
  constexpr std::size_t kNotWelded = ~std::size_t(0);
  std::size_t read = kNotWelded;
  try {
    ImportResult result = import_checked(path, &read);
    vertices_read = read == kNotWelded ? result.soup.positions.size() : read;
    return result;
  } catch (const ImporterCrash&) {
    throw;
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw InputError(path.string() + ": out of memory while reading");
  }
}

ImportResult import_mesh_bytes(std::string_view bytes, std::string_view extension) {
  const std::string ext = lower_extension(extension);
  check_extension(ext);
  try {
    return import_data(bytes, ext, nullptr);
  } catch (const std::bad_alloc&) {
    throw InputError("out of memory while reading");
  }
}

}  // namespace gg
