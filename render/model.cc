#include "render/model.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <regex>

#include "engine/core/errors.h"
#include "engine/core/euler.h"

namespace quadsim {
namespace {

// sRGB-encoded material colour (as model files store them) to linear light.
float toLinear(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return out;
}

struct Walker {
  const aiScene* scene;
  const VehicleConfig* vehicle;
  const std::string* path;
  std::vector<ModelPart>* parts;
  std::vector<Eigen::AlignedBox3d>* rotor_boxes;
  bool found_body = false;

  // Appends a node's meshes (and those of its children) to the part `channel`.
  void walk(const aiNode* node, const Eigen::Matrix4d& parent, int channel) {
    const Eigen::Matrix4d global = parent * toEigen(node->mTransformation);
    const std::string name = node->mName.C_Str();
    static const std::regex kRotor("^rotor([0-9]+)$");
    std::smatch m;
    int here = channel;
    if (name == "body") found_body = true;
    if (std::regex_match(name, m, kRotor)) {
      const long k = std::stol(m[1].str());
      if (k < 1 || static_cast<size_t>(k) > vehicle->rotors.size())
        throw InputError(*path, 0, "node " + name,
                         "vehicle " + vehicle->name + " has rotors rotor1..rotor" +
                             std::to_string(vehicle->rotors.size()));
      here = static_cast<int>(k - 1);
    }
    if (node->mNumMeshes > 0) {
      ModelPart part;
      part.node = name;
      part.channel = here;
      const Eigen::Matrix3d normal_matrix = global.topLeftCorner<3, 3>().inverse().transpose();
      for (unsigned i = 0; i < node->mNumMeshes; ++i) {
        const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
        if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
        aiColor4D diffuse(0.6f, 0.6f, 0.6f, 1.0f);
        scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
        const float rgb[3] = {toLinear(diffuse.r), toLinear(diffuse.g), toLinear(diffuse.b)};
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
          const aiFace& face = mesh->mFaces[f];
          if (face.mNumIndices != 3) continue;
          for (unsigned j = 0; j < 3; ++j) {
            const unsigned idx = face.mIndices[j];
            const aiVector3D& v = mesh->mVertices[idx];
            const Eigen::Vector3d p = (global * Eigen::Vector4d(v.x, v.y, v.z, 1)).head<3>();
            Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
            if (mesh->HasNormals()) {
              const aiVector3D& nn = mesh->mNormals[idx];
              n = (normal_matrix * Eigen::Vector3d(nn.x, nn.y, nn.z)).normalized();
            }
            for (double c : {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()})
              part.vertices.push_back(static_cast<float>(c));
            part.vertices.insert(part.vertices.end(), rgb, rgb + 3);
            if (here >= 0) (*rotor_boxes)[static_cast<size_t>(here)].extend(p);
          }
        }
      }
      if (!part.vertices.empty()) parts->push_back(std::move(part));
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], global, here);
  }
};

}  // namespace

Eigen::Matrix3d modelRotation(const Eigen::Vector3d& rotation_deg) {
  return quatFromEuler(degToRad(rotation_deg.x()), degToRad(rotation_deg.y()),
                       degToRad(rotation_deg.z()))
      .toRotationMatrix();
}

Model Model::load(const VehicleConfig& vehicle) {
  Model model;
  model.path_ = vehicle.model.path;
  if (model.path_.empty())
    throw InputError(vehicle.file, 0, "model",
                     "vehicle " + vehicle.name + " has no model: add model: {file: ...} to draw it");
  Assimp::Importer importer;
  // Keep the node tree (no PreTransformVertices / OptimizeGraph: they merge the rotors);
  // AC3D gives no normals: smooth them up to 45 degrees so boxes keep sharp edges.
  importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, 45.0f);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_LINE | aiPrimitiveType_POINT);
  const aiScene* scene = importer.ReadFile(
      model.path_, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                       aiProcess_GenSmoothNormals);
  if (scene == nullptr || scene->mRootNode == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw InputError(model.path_, 0, "model", std::string("assimp cannot read it: ") + importer.GetErrorString());
  std::vector<Eigen::AlignedBox3d> boxes(vehicle.rotors.size());
  Walker w{scene, &vehicle, &model.path_, &model.parts_, &boxes};
  w.walk(scene->mRootNode, Eigen::Matrix4d::Identity(), -1);
  if (!w.found_body)
    throw InputError(model.path_, 0, "model", "no node named body (the model needs body and rotor1..rotor" +
                                                  std::to_string(vehicle.rotors.size()) + ")");
  if (model.parts_.empty()) throw InputError(model.path_, 0, "model", "holds no triangles");

  const Eigen::Matrix3d R_BM = modelRotation(vehicle.model.rotation_deg);
  model.B_from_M_ = Eigen::Affine3d::Identity();
  model.B_from_M_.linear() = R_BM * vehicle.model.scale;
  model.rotors_.resize(vehicle.rotors.size());
  for (size_t i = 0; i < vehicle.rotors.size(); ++i) {
    RotorPivot& r = model.rotors_[i];
    r.present = !boxes[i].isEmpty();
    if (r.present) r.pivot_M = boxes[i].center();
    r.axis_M = R_BM.transpose() * vehicle.rotors[i].axis_B;
  }
  for (const ModelPart& part : model.parts_)
    for (size_t v = 0; v < part.vertexCount(); ++v) {
      const Eigen::Vector3d p(part.vertices[9 * v], part.vertices[9 * v + 1], part.vertices[9 * v + 2]);
      model.radius_m_ = std::max(model.radius_m_, (model.B_from_M_ * p).norm());
    }
  return model;
}

size_t Model::triangleCount() const {
  size_t n = 0;
  for (const ModelPart& p : parts_) n += p.vertexCount() / 3;
  return n;
}

Eigen::Affine3d Model::rotorTransform(size_t channel, double angle_rad) const {
  if (channel >= rotors_.size() || !rotors_[channel].present) return Eigen::Affine3d::Identity();
  const RotorPivot& r = rotors_[channel];
  return Eigen::Translation3d(r.pivot_M) * Eigen::AngleAxisd(angle_rad, r.axis_M) *
         Eigen::Translation3d(-r.pivot_M);
}

}  // namespace quadsim
