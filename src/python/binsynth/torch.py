"""binsynth scenes as a PyTorch IterableDataset (needs Debian's python3-torch).

    ds = binsynth.torch.IterableDataset("configs/bin_picking_30.yaml", seed=1)
    loader = torch.utils.data.DataLoader(ds, batch_size=None, num_workers=2)

With a camera rig (docs/rigs.md) a sample is one sensor's view: `sensor` (a name or an index,
default the first) chooses which; its `rgb`, `gray` and `depth` are left out where the sensor
lacks the modality.

Each DataLoader worker makes its own scenes (scene index k goes to worker k mod num_workers),
so every sample is made once, deterministically per (seed, scene, view), whatever the number of
workers. Samples are dicts of tensors; the gt fields have one row per annotated instance, so
batch with batch_size=None or a collate function of your own.
"""
import numpy as np
import torch
import torch.utils.data

import binsynth


def _sample(view):
    gt = view.gt
    n = len(gt)
    images = {}
    for name in ("rgb", "gray", "depth"):
        a = getattr(view, name)
        if a is not None:
            # copies: the view's arrays are read-only (16-bit grey as int32: torch has no uint16)
            images[name] = torch.from_numpy(np.array(a, dtype=np.int32 if a.dtype == np.uint16 else a.dtype))
    return {
        "scene_id": torch.tensor(view.scene_id),
        "view_id": torch.tensor(view.view_id),
        **images,
        "instance_ids": torch.from_numpy(np.array(view.instance_ids)),
        "cam_K": torch.from_numpy(np.array(view.cam_K)),
        "obj_ids": torch.tensor([g["obj_id"] for g in gt], dtype=torch.int64),
        "cam_R_m2c": torch.from_numpy(np.array([g["cam_R_m2c"] for g in gt]).reshape(n, 3, 3)),
        "cam_t_m2c": torch.from_numpy(np.array([g["cam_t_m2c"] for g in gt]).reshape(n, 3)),
        "bbox_visib": torch.tensor([g["bbox_visib"] for g in gt], dtype=torch.int64).reshape(n, 4),
        "visib_fract": torch.tensor([g["visib_fract"] for g in gt], dtype=torch.float64),
    }


class IterableDataset(torch.utils.data.IterableDataset):
    """Every view of every scene of a config (or of `scenes`, a list of scene ids).

    threads: each worker's thread budget (default: 1 in a DataLoader worker, every core in the
    main process)."""

    def __init__(self, config, seed=None, scenes=None, threads=None, sensor=0):
        super().__init__()
        self.sensor = sensor
        self.config = binsynth.load_config(config) if isinstance(config, str) else config
        self.seed = seed
        self.threads = threads
        parsed = binsynth._parsed(self.config)
        self.scenes = list(range(parsed.first_scene, parsed.first_scene + parsed.scenes)) if scenes is None else list(scenes)

    def __iter__(self):
        info = torch.utils.data.get_worker_info()
        worker, workers = (0, 1) if info is None else (info.id, info.num_workers)
        threads = self.threads if self.threads is not None else (None if info is None else 1)
        g = binsynth.Generator(self.config, seed=self.seed, threads=threads)
        for index, k in enumerate(self.scenes):
            if index % workers != worker:
                continue
            scene = g.scene(k)
            for v in range(len(scene.views)):
                yield _sample(scene.view(v, self.sensor))
