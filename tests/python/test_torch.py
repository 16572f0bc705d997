# binsynth.torch.IterableDataset: two DataLoader workers give the same samples as one process.
import hashlib

import numpy as np
import pytest

torch = pytest.importorskip("torch")  # Debian's python3-torch (scripts/setup --tests installs it)
import binsynth.torch  # noqa: E402


def digest(sample):
    h = hashlib.sha256()
    for key in ("rgb", "depth", "instance_ids", "cam_R_m2c", "cam_t_m2c", "obj_ids"):
        h.update(np.ascontiguousarray(sample[key].numpy()).tobytes())
    return (int(sample["scene_id"]), int(sample["view_id"]), h.hexdigest())


def test_two_workers_give_the_samples_of_one_process(tiny):
    ds = binsynth.torch.IterableDataset(str(tiny["config"]), seed=11)
    one = sorted(digest(s) for s in torch.utils.data.DataLoader(ds, batch_size=None, num_workers=0))
    two = sorted(digest(s) for s in torch.utils.data.DataLoader(ds, batch_size=None, num_workers=2))
    assert len(one) == 6 and len({(a, b) for a, b, _ in one}) == 6
    assert one == two


def test_samples_hold_the_views_arrays(tiny):
    ds = binsynth.torch.IterableDataset(binsynth.load_config(tiny["config"]), seed=11, scenes=[2])
    samples = list(ds)
    view = binsynth.Generator(tiny["config"], seed=11).scene(2).views[1]
    s = samples[1]
    assert s["rgb"].dtype == torch.uint8 and tuple(s["rgb"].shape) == (120, 160, 3)
    assert np.array_equal(s["rgb"].numpy(), view.rgb) and np.array_equal(s["depth"].numpy(), view.depth)
    assert s["cam_R_m2c"].shape == (len(view.gt), 3, 3)
    assert np.allclose(s["cam_t_m2c"].numpy(), np.array([g["cam_t_m2c"] for g in view.gt]))
