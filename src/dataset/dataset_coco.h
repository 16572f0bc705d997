#pragma once
// The dataset-level COCO file (coco_annotations.json at the dataset root; with a rig one per
// sensor, coco_annotations_{sensor}.json): every scene's scene_gt_coco.json (of that sensor)
// merged in scene order, image ids k * 1000 + view and file names relative to the root. It is written only when every scene the job asked for is complete, by whichever
// process completes the last one or by `binsynth finalize`; its bytes depend only on the scene
// files, never on which shard finished first.
#include <filesystem>
#include <string>
#include <vector>

#include "dataset/bop_layout.h"

namespace binsynth {

// The scenes of `split` (ids) that are missing or not complete (every layout's four files).
std::vector<int> incompleteScenes(const std::filesystem::path& split, const std::vector<int>& scenes,
                                  const std::vector<BopLayout>& layouts = {BopLayout{}});
// "000001, 000003, ..." (the first five).
std::string sceneList(const std::vector<int>& scenes);

// The merged COCO text of the scenes (ids, all complete).
std::string datasetCocoText(const std::filesystem::path& root, const std::string& splitName, const std::vector<int>& scenes,
                            const std::string& datasetName, const BopLayout& layout = {});

struct FinalizeResult {
  bool written = false;          // coco_annotations.json is now complete
  std::vector<int> incomplete;   // else the scenes still missing
  int scenes = 0;                // how many the dataset holds
};
// Writes coco_annotations.json (each layout's) when all the scenes (ids) of root/splitName are complete.
FinalizeResult finalizeDataset(const std::filesystem::path& root, const std::string& splitName, const std::vector<int>& scenes,
                               const std::string& datasetName, const std::vector<BopLayout>& layouts = {BopLayout{}});

}  // namespace binsynth
