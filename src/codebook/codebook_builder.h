#pragma once
// Builds a codebook folder: rotations.npy, images.npy, boxes.npy, indices.npy, [depth.npy],
// codebook.json and contact_sheet.png. Entries are rendered in parallel batches and streamed
// to disk in grid order: memory stays bounded whatever the size, bytes are identical for any
// thread count.
#include <filesystem>
#include <functional>
#include <memory>

#include "codebook/codebook_renderer.h"
#include "codebook/rotation_grid.h"
#include "codebook/symmetry.h"

namespace binsynth {

struct CodebookSpec {
  RotationGrid grid;
  SymmetrySpec symmetry;
  CodebookRenderSettings render;
  bool contactSheet = true;
  int coveringProbes = 3000;  // random probes (plus ascent) to measure the covering radius
  uint64_t seed = 1;
  std::string modelSource;    // recorded in codebook.json
};

struct CodebookStats {
  size_t fullGridSize = 0, entries = 0;
  double seconds = 0, coveringDeg = 0;
  int64_t rays = 0;
  size_t emptyEntries = 0;
};

CodebookStats buildCodebook(const std::shared_ptr<const Model>& model, const CodebookSpec& spec, const std::filesystem::path& outDir);

}  // namespace binsynth
