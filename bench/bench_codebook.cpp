// Codebook: the `aae` preset (92232 crops at 128x128) for a part, end to end (grid, render,
// NPY writing), next to the naive way (full 720x540 render, then crop and resize) timed on an
// evenly spread sample of the same rotations in the same run.
// Usage: bench_codebook PART.ply OUT_DIR [--sample 1000]
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "assets/model_loader.h"
#include "codebook/codebook_builder.h"

using namespace binsynth;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s PART.ply OUT_DIR [--sample N]\n", argv[0]);
    return 2;
  }
  int sample = 1000;
  if (argc >= 5 && std::string(argv[3]) == "--sample") sample = std::atoi(argv[4]);
  const auto model = std::make_shared<const Model>(loadModel(argv[1], {}));
  CodebookSpec spec;
  spec.grid = aaeGrid(false);
  spec.modelSource = argv[1];
  const CodebookStats st = buildCodebook(model, spec, argv[2]);
  EmbreeDevice dev;
  Scene scene;
  scene.models.push_back(model);
  EmbreeScene es(dev, scene);
  std::vector<size_t> idx;
  for (int i = 0; i < sample; ++i) idx.push_back(size_t(i) * spec.grid.rotations.size() / sample);
  auto timeIt = [&](bool naive) {
    const auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(size_t(0), idx.size(), [&](size_t i) {
      setTracingFloatMode();
      const Mat3d& r = spec.grid.rotations[idx[i]];
      const CodebookEntry e = naive ? renderCodebookEntryNaive(es, r, spec.render) : renderCodebookEntry(es, r, spec.render);
      (void)e;
    });
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / idx.size();
  };
  const double fast = timeIt(false), naive = timeIt(true);
  std::printf("part %s: %zu triangles; aae preset: %zu crops of %dx%d\n", argv[1], model->triangleCount(), st.entries, spec.render.cropSize,
              spec.render.cropSize);
  std::printf("full codebook (grid, covering-radius check, render, NPY write): %.2f s total, %.3f ms per crop (target < 60 s)\n", st.seconds,
              1e3 * st.seconds / st.entries);
  std::printf("same %d sampled rotations: fast %.3f ms/crop, naive full-image render %.3f ms/crop -> %.1fx faster (target >= 10x); "
              "naive full preset would take ~%.0f s\n",
              sample, 1e3 * fast, 1e3 * naive, naive / fast, naive * st.entries);
  std::printf("measured covering radius %.2f deg (predicted %.2f)\n", st.coveringDeg, spec.grid.predictedCoveringDeg);
  return 0;
}
