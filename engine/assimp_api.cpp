#include "engine/assimp_api.h"

#include "engine/shared_library.h"

namespace a3d {

const AssimpApi& assimp_api() {
  static const AssimpApi api = [] {
    const SharedLibrary assimp("libassimp.so.5", "reading a scene file (glTF, FBX, COLLADA, ...)",
                               ErrorKind::kBadInput);
    AssimpApi loaded;
#define A3D_BIND(name) assimp.bind(loaded.name, #name)
    A3D_BIND(aiCreatePropertyStore);
    A3D_BIND(aiReleasePropertyStore);
    A3D_BIND(aiSetImportPropertyInteger);
    A3D_BIND(aiImportFileExWithProperties);
    A3D_BIND(aiImportFileFromMemoryWithProperties);
    A3D_BIND(aiReleaseImport);
    A3D_BIND(aiGetErrorString);
    A3D_BIND(aiGetMaterialTexture);
    A3D_BIND(aiGetMaterialFloatArray);
    A3D_BIND(aiGetMaterialIntegerArray);
    A3D_BIND(aiGetMaterialColor);
    A3D_BIND(aiGetMaterialString);
#undef A3D_BIND
    return loaded;
  }();
  return api;
}

}  // namespace a3d

// aiMaterial::Get (inline, material.inl) calls these by name; they run only on a material of a
// scene the loaded library made, so the library is loaded by then.
extern "C" {

aiReturn aiGetMaterialFloatArray(const aiMaterial* material, const char* key, unsigned int type,
                                 unsigned int index, ai_real* out, unsigned int* max) {
  return a3d::assimp_api().aiGetMaterialFloatArray(material, key, type, index, out, max);
}

aiReturn aiGetMaterialIntegerArray(const aiMaterial* material, const char* key, unsigned int type,
                                   unsigned int index, int* out, unsigned int* max) {
  return a3d::assimp_api().aiGetMaterialIntegerArray(material, key, type, index, out, max);
}

aiReturn aiGetMaterialColor(const aiMaterial* material, const char* key, unsigned int type,
                            unsigned int index, aiColor4D* out) {
  return a3d::assimp_api().aiGetMaterialColor(material, key, type, index, out);
}

aiReturn aiGetMaterialString(const aiMaterial* material, const char* key, unsigned int type,
                             unsigned int index, aiString* out) {
  return a3d::assimp_api().aiGetMaterialString(material, key, type, index, out);
}

}  // extern "C"
