// The assimp functions the scene import calls, loaded from libassimp.so.5 (and with it its
// draco, minizip, xml2 and zlib) the first time a scene file is read, so that commands reading
// OFF/OBJ or no mesh at all never map it. Its C API (cimport.h) rather than Assimp::Importer:
// plain functions that dlsym can find. The headers still give aiScene's layout and the
// inline helpers (aiMatrix4x4, aiQuaternion, aiMetadata::Get). Private to a3d_engine
// (scene_import.cpp).
#pragma once

#include <assimp/cimport.h>
#include <assimp/material.h>
#include <assimp/scene.h>

namespace a3d {

#define A3D_ASSIMP_FUNCTION(name) decltype(&::name) name = nullptr
struct AssimpApi {
  A3D_ASSIMP_FUNCTION(aiCreatePropertyStore);
  A3D_ASSIMP_FUNCTION(aiReleasePropertyStore);
  A3D_ASSIMP_FUNCTION(aiSetImportPropertyInteger);
  A3D_ASSIMP_FUNCTION(aiImportFileExWithProperties);
  A3D_ASSIMP_FUNCTION(aiImportFileFromMemoryWithProperties);
  A3D_ASSIMP_FUNCTION(aiReleaseImport);
  A3D_ASSIMP_FUNCTION(aiGetErrorString);
  A3D_ASSIMP_FUNCTION(aiGetMaterialTexture);
  // What aiMaterial::Get's inline templates in material.inl call (assimp_api.cpp defines
  // these names, forwarding here).
  A3D_ASSIMP_FUNCTION(aiGetMaterialFloatArray);
  A3D_ASSIMP_FUNCTION(aiGetMaterialIntegerArray);
  A3D_ASSIMP_FUNCTION(aiGetMaterialColor);
  A3D_ASSIMP_FUNCTION(aiGetMaterialString);
};
#undef A3D_ASSIMP_FUNCTION

// libassimp.so.5, opened and bound on the first call (thread-safe; a failed load is tried
// again on the next call). Throws SharedLibraryError (ErrorKind::kBadInput: the scene file
// cannot be read here) naming the library or function that is missing.
const AssimpApi& assimp_api();

}  // namespace a3d
