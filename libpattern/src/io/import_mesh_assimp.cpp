// Reading through assimp (STL, glTF/GLB, FBX, DAE, 3DS, and any format on request).
//
// No post-processing step is asked for: we fan-triangulate polygons ourselves (as our OBJ/OFF
// readers do), skip points and lines counting them, and apply the node transforms in double
// precision while walking the node tree, so that instanced meshes appear once per instance and
// group selection can use node names as well as mesh names. Welding by position is done by the
// common code afterwards (assimp's JoinIdenticalVertices keeps UV seams split).
#include <assimp/BaseImporter.h>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/import_mesh_internal.h"
#include "pattern/error.h"

namespace pattern::detail {
namespace {

std::string assimp_version() {
  return "assimp " + std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) + "." +
         std::to_string(aiGetVersionPatch());
}

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return e;
}

class SceneReader {
 public:
  SceneReader(const aiScene& scene, const std::string& what, bool skip_root_transform)
      : scene_(scene), what_(what), skip_root_transform_(skip_root_transform) {
    raw_.reader = assimp_version();
    raw_.indexed = false;
  }

  RawMesh read() {
    if (scene_.mRootNode) visit(*scene_.mRootNode, Eigen::Matrix4d::Identity(), true);
    return std::move(raw_);
  }

 private:
  int name_id(const std::string& name) {
    auto [it, inserted] = names_.emplace(name, static_cast<int>(raw_.names.size()));
    if (inserted) raw_.names.push_back(name);
    return it->second;
  }

  int label_of(const std::string& node_name, const std::string& mesh_name) {
    std::vector<int> set;
    // assimp's FBX reader adds helper nodes named "...$AssimpFbx$..."; they are not the user's names.
    if (!node_name.empty() && node_name.find("$AssimpFbx$") == std::string::npos) set.push_back(name_id(node_name));
    if (!mesh_name.empty()) set.push_back(name_id(mesh_name));
    std::sort(set.begin(), set.end());
    set.erase(std::unique(set.begin(), set.end()), set.end());
    auto [it, inserted] = labels_.emplace(set, static_cast<int>(raw_.labels.size()));
    if (inserted) raw_.labels.push_back(set);
    return it->second;
  }

  void visit(const aiNode& node, const Eigen::Matrix4d& parent, bool is_root) {
    const Eigen::Matrix4d transform =
        is_root && skip_root_transform_ ? parent : Eigen::Matrix4d(parent * to_eigen(node.mTransformation));
    const std::string node_name = node.mName.C_Str();
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
      const unsigned m = node.mMeshes[i];
      if (m >= scene_.mNumMeshes || !scene_.mMeshes[m])
        throw Error(ErrorCode::bad_mesh, what_ + ": node '" + node_name + "' refers to mesh " + std::to_string(m) +
                                             ", which the file does not have",
                    "the file is corrupt; export it again");
      add_mesh(*scene_.mMeshes[m], m, transform, label_of(node_name, scene_.mMeshes[m]->mName.C_Str()));
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
      if (node.mChildren[c]) visit(*node.mChildren[c], transform, false);
  }

  void add_mesh(const aiMesh& mesh, unsigned index, const Eigen::Matrix4d& transform, int label) {
    const int base = static_cast<int>(raw_.positions.size());
    const bool identity = transform == Eigen::Matrix4d::Identity();
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& a = mesh.mVertices[v];
      Vec3 p(a.x, a.y, a.z);
      if (!identity) {
        const Eigen::Vector4d q = transform * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
        p = q.head<3>() / q.w();
      }
      if (!p.allFinite())
        throw Error(ErrorCode::bad_mesh,
                    what_ + ": mesh " + std::to_string(index) + " ('" + mesh.mName.C_Str() + "'), vertex " +
                        std::to_string(v) + " has a non-finite coordinate",
                    "fix or remove the vertex in the program that wrote the file");
      raw_.positions.push_back(p);
    }
    std::vector<int> corners;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      corners.clear();
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices)
          throw Error(ErrorCode::bad_mesh,
                      what_ + ": mesh " + std::to_string(index) + ", face " + std::to_string(f) + " refers to vertex " +
                          std::to_string(face.mIndices[k]) + ", but the mesh has " + std::to_string(mesh.mNumVertices),
                      "the file is corrupt; export it again");
        corners.push_back(base + static_cast<int>(face.mIndices[k]));
      }
      add_polygon(raw_, corners, label);
    }
  }

  const aiScene& scene_;
  const std::string& what_;
  bool skip_root_transform_;
  RawMesh raw_;
  std::map<std::string, int> names_;
  std::map<std::vector<int>, int> labels_;
};

// When the importers that claim a file's extension refuse it, assimp guesses the format from the
// content and hands the bytes to whichever importer's signature matches: fuzz_import found a
// mutated binary PLY, read as .gltf, that crashed assimp's PLY reader (SEGV) that way, past our
// PLY check. So only the importers of the named format stay registered: a file is read as the
// format its extension names, or refused.
void keep_only_importers_of(Assimp::Importer& importer, MeshFormat format) {
  const std::string extension(to_string(format));
  std::vector<Assimp::BaseImporter*> others;
  for (size_t i = 0; i < importer.GetImporterCount(); ++i) {
    const aiImporterDesc* info = importer.GetImporterInfo(i);
    std::istringstream list(info && info->mFileExtensions ? info->mFileExtensions : "");
    bool claims = false;
    for (std::string e; list >> e;) claims = claims || e == extension;
    if (!claims) others.push_back(importer.GetImporter(i));
  }
  // UnregisterLoader hands the importer back to us (the Importer deletes only registered ones).
  for (Assimp::BaseImporter* other : others)
    if (importer.UnregisterLoader(other) == aiReturn_SUCCESS) delete other;
}

// Properties that keep assimp from doing work we throw away, or from changing coordinates:
// the scene's "units" say what the file's numbers mean, and we keep the file's axes. FBX skin
// weights (bones) are not read: with two bones of one name assimp 5.2.4 frees a node twice when
// the scene is deleted (fuzz_import: animation_with_skeleton.fbx with 'Bone.010' renamed
// 'Bone.011' aborted `pattern info`), and the mesh is the same without them.
void configure(Assimp::Importer& importer, MeshFormat format) {
  keep_only_importers_of(importer, format);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_ANIMATIONS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_CAMERAS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_LIGHTS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_WEIGHTS, false);
}

// assimp's COLLADA reader folds the file's <unit meter="..."> into the root node's transform
// (a cm file comes back in metres); the root node of a COLLADA scene has no transform of its
// own, so skipping it gives the file's numbers, which the scene's "units" then convert.
RawMesh convert(const aiScene* scene, Assimp::Importer& importer, const std::string& what, MeshFormat format) {
  if (!scene) {
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "unknown reason";
    throw Error(ErrorCode::bad_mesh, what + ": assimp cannot read it: " + reason,
                "check that the file is complete and that its extension matches its format");
  }
  return SceneReader(*scene, what, format == MeshFormat::dae).read();
}

}  // namespace

RawMesh read_with_assimp_file(const std::string& path, MeshFormat format, const std::string& what) {
  Assimp::Importer importer;
  configure(importer, format);
  return convert(importer.ReadFile(path, 0), importer, what, format);
}

RawMesh read_with_assimp_memory(std::string_view bytes, MeshFormat format, const std::string& what) {
  if (bytes.empty())
    throw Error(ErrorCode::bad_mesh, what + ": the file is empty", "export the mesh again; the file holds no data");
  Assimp::Importer importer;
  configure(importer, format);
  const std::string hint(to_string(format));
  return convert(importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, hint.c_str()), importer, what, format);
}

}  // namespace pattern::detail
