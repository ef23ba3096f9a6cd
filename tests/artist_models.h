// The rigged characters of Debian's assimp-testmodels with the artist's skeleton of each, for
// the tests and the benchmark that score our rigs against them (tests/bench/bench_artist.cpp,
// tests/skeleton/artist_models_test.cpp): which file holds the artist's bones, which of them
// are the limb tips and which the major joints.
#pragma once

#include "engine/raw_mesh.h"
#include "engine/scene_import.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace a3d::test {

// Where a model's artist skeleton comes from: its own file, or another file of the package
// holding the same mesh with the artist's bones, whose coordinates `to_model` maps onto the
// model's (checked: the mapped surfaces must coincide).
struct Reference {
  const char* file = nullptr;  // nullptr: the model's own file
  glm::dmat3 to_model{1.0};
};

struct ModelCase {
  const char* model;
  std::optional<Reference> reference;  // none: no file of the package has this model's bones
  std::vector<std::string> tips;
  std::vector<std::string> major;
  const char* note;
};

std::vector<ModelCase> model_cases();

struct Artist {
  FileSkeleton skeleton;  // in the model's coordinates
  std::string source;     // the file it came from
};

// The artist's skeleton of `model` (read from `models`/c.model as `scene`), from its own file
// or its reference mapped into the model's coordinates; none for a model without one. Throws
// std::runtime_error when a reference file mapped does not give the model's surface.
std::optional<Artist> load_artist(const std::filesystem::path& models, const ModelCase& c,
                                  const ImportedScene& scene);

// The positions of the artist's joints called `names`; throws std::runtime_error naming
// `model` and the joint when one is missing.
std::vector<glm::dvec3> positions_named(const Artist& artist, const std::vector<std::string>& names,
                                        const std::string& model);

}  // namespace a3d::test
