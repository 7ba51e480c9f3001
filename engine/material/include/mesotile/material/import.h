// mesotile-bake --import DIR: a material file from a folder of texture maps, recognised by their
// file names as the texture libraries name them (docs/MATERIALS.md "Importing a texture set"):
//   ambientCG   <set>_Color, _Displacement, _NormalGL, _NormalDX, _Roughness, _Metalness, _AmbientOcclusion
//   Poly Haven  <set>_diff_<res>, _disp_, _nor_gl_, _nor_dx_, _rough_, _metal_, _ao_, _arm_ (packed AO R, rough G, metal B)
//   plain       albedo / color / diffuse, height / displacement, normal, roughness, metallic, ao
// For the height it takes the file of the highest bit depth (float EXR over 16-bit PNG over 8-bit
// PNG over JPG, whose blocks show as relief); for the other maps lossless before lossy likewise.
#pragma once

#include <mesotile/core/file.h>

#include <optional>
#include <string>
#include <vector>

namespace mesotile::material {

struct ImportOptions {
  std::string name;              // empty: the set's own name (the files' common prefix), else the folder's
  std::optional<double> tile_size;  // metres; none: guessed (1 m), said so in a comment
  fs::path out;                  // the material file to write; paths in it are relative to its folder
};

struct ImportedFile {
  std::string role;   // "albedo", "height", "normal", "roughness", "metallic", "occlusion", "orm"
  fs::path path;
  std::string why;    // how it was recognised, and why it won over others for its role
};

struct ImportResult {
  std::string name;
  std::string scheme;                       // "ambientCG", "Poly Haven", "plain"
  std::vector<ImportedFile> placed;
  std::vector<std::string> guesses;         // what the file states without knowing (comments in it too)
  std::vector<std::string> unplaced;        // "FILE: why" for every file in DIR not used
  std::string toml;                         // the material file's text
};

// Reads DIR and builds the material text. Throws Error: FileNotFound (no such folder),
// ImportIncomplete-like ConfigMissingKey when no height map is recognised (naming what was seen).
ImportResult import_texture_set(const fs::path& dir, const ImportOptions& options);

// import_texture_set, then writes options.out atomically.
ImportResult import_material_file(const fs::path& dir, const ImportOptions& options);

}  // namespace mesotile::material
