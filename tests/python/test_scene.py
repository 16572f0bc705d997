# The scene layer in memory equals the CLI's files, read back by independent readers (pypng,
# json): RGB exactly (PNG), depth within its quantisation, masks exactly, poses and gt_info.
import numpy as np
import pytest

import binsynth
from conftest import load_json, read_png, run_cli, tree_bytes, write_config


def rle_decode(counts, h, w):
    flat = np.zeros(h * w, dtype=bool)
    pos, val = 0, False
    for c in counts:
        flat[pos:pos + c] = val
        pos += c
        val = not val
    return flat.reshape(w, h).T  # COCO: column-major


@pytest.fixture(scope="module")
def scene1(tiny):
    g = binsynth.Generator(binsynth.load_config(tiny["config"]), seed=11, threads=2)
    return g.scene(1)


def test_views_equal_the_cli_files(tiny, scene1):
    d = tiny["cli"] / "train_pbr" / "000001"
    cams, gts, infos = load_json(d / "scene_camera.json"), load_json(d / "scene_gt.json"), load_json(d / "scene_gt_info.json")
    coco = load_json(d / "scene_gt_coco.json")
    assert len(scene1.views) == 2
    for v in range(2):
        view = scene1.views[v]
        im = "{:06d}".format(v)
        assert np.array_equal(view.rgb, read_png(d / "rgb" / (im + ".png")))
        scale = cams[str(v)]["depth_scale"]
        for arr, folder in ((view.depth, "depth"), (view.depth_gt, "depth_gt")):
            png = read_png(d / folder / (im + ".png")).astype(np.float64)
            assert arr.dtype == np.float32 and arr.shape == png.shape
            assert np.all(np.abs(arr / scale - png) <= 0.5 + 1e-6), folder  # within the 16-bit quantisation
            assert np.array_equal(arr == 0, png == 0)
        assert np.allclose(view.cam_K.ravel(), cams[str(v)]["cam_K"])
        assert np.allclose(view.cam_R_w2c.ravel(), cams[str(v)]["cam_R_w2c"])
        assert np.allclose(view.cam_t_w2c, cams[str(v)]["cam_t_w2c"])
        gt = view.gt
        assert len(gt) == len(gts[str(v)]) == len(scene1.obj_ids)
        vis, amodal = view.masks_visib, view.masks()
        for g, (mine, theirs, info) in enumerate(zip(gt, gts[str(v)], infos[str(v)])):
            assert mine["obj_id"] == theirs["obj_id"]
            assert np.allclose(mine["cam_R_m2c"].ravel(), theirs["cam_R_m2c"], atol=1e-12)
            assert np.allclose(mine["cam_t_m2c"], theirs["cam_t_m2c"], atol=1e-9)
            for key in ("px_count_all", "px_count_valid", "px_count_visib"):
                assert mine[key] == info[key]
            assert list(mine["bbox_obj"]) == info["bbox_obj"] and list(mine["bbox_visib"]) == info["bbox_visib"]
            assert mine["visib_fract"] == pytest.approx(info["visib_fract"], abs=1e-12)
            name = "{}_{:06d}.png".format(im, g)
            assert np.array_equal(vis[g], read_png(d / "mask_visib" / name) > 0)
            assert np.array_equal(amodal[g], read_png(d / "mask" / name) > 0)
        for a in coco["annotations"]:
            if a["image_id"] == v:
                assert a["area"] == int(rle_decode(a["segmentation"]["counts"], 120, 160).sum())


def test_instance_ids_are_the_first_hit_gt_index(tmp_path):
    # Under the exact rule mask_visib is the first-hit partition: instance_ids == g is mask g.
    cfg = write_config(tmp_path, rule="exact")
    g = binsynth.Generator(cfg, seed=5)
    view = g.scene(0).views[1]
    ids, vis = view.instance_ids, view.masks_visib
    assert ids.dtype == np.int32 and ids.shape == (120, 160)
    assert ids.min() == -1 and ids.max() == len(view.gt) - 1
    for k in range(len(view.gt)):
        assert np.array_equal(ids == k, vis[k])
    assert np.all((ids >= 0) <= (view.depth_gt > 0))
    n = view.normals
    hit = view.depth_gt > 0
    assert n.shape == (120, 160, 3) and np.allclose(np.linalg.norm(n[hit], axis=1), 1, atol=1e-4)
    assert np.all(n[~hit] == 0)


def test_arrays_are_read_only_views_of_one_frame(scene1):
    view = scene1.views[0]
    a, b = view.rgb, view.rgb
    assert a.ctypes.data == b.ctypes.data and not a.flags.writeable and not a.flags.owndata
    with pytest.raises(ValueError):
        a[0, 0, 0] = 1
    assert scene1.views[0].depth.ctypes.data == view.depth.ctypes.data  # rendered once, cached
    assert scene1.views[-1].view_id == 1
    with pytest.raises(IndexError):
        scene1.views[2]
    assert [v.view_id for v in scene1.views] == [0, 1]


def test_arrays_outlive_their_scene_and_generator(tiny):
    g = binsynth.Generator(tiny["config"], seed=11, threads=1)
    rgb = g.scene(0).views[0].rgb
    del g
    assert rgb.shape == (120, 160, 3) and int(rgb.sum()) > 0


def test_write_bop_writes_what_generate_writes(tmp_path, tiny, scene1):
    scene1.views[1]  # one view rendered already, the other on demand
    binsynth.write_bop(scene1, tmp_path / "py")
    run_cli("--seed", 11, "generate", tiny["config"], "--out", tmp_path / "cli", "--only-scene", 1)
    assert tree_bytes(tmp_path / "py") == tree_bytes(tmp_path / "cli")


def test_same_arrays_for_any_thread_count_and_order(tiny):
    a = binsynth.Generator(tiny["config"], seed=11, threads=1).scene(2)
    b = binsynth.Generator(tiny["config"], seed=11, threads=2).scene(2)
    vb1 = b.views[1]  # the other order
    assert np.array_equal(a.views[0].rgb, b.views[0].rgb)
    assert np.array_equal(a.views[1].depth, vb1.depth)
    assert a.records["physics"] == b.records["physics"]
    assert a.records["physics"]["parts_placed"] == len(a.obj_ids)


def test_bad_scene_and_generator_arguments(tiny):
    g = binsynth.Generator(tiny["config"], seed=11, threads=1)
    assert g.scene_ids == [0, 1, 2]
    for bad, err in ((3, IndexError), (-1, IndexError), ("0", TypeError), (1.0, TypeError), (True, TypeError)):
        with pytest.raises(err):
            g.scene(bad)
    for kw, err in (({"seed": -1}, ValueError), ({"seed": 2**63}, ValueError), ({"seed": "1"}, TypeError),
                    ({"threads": -2}, ValueError), ({"threads": 1.5}, TypeError)):
        with pytest.raises(err):
            binsynth.Generator(tiny["config"], **kw)
    with pytest.raises(TypeError):
        binsynth.write_bop("not a scene", "/tmp/x")


def test_a_fuzz_over_the_scene_layer_arguments_never_crashes(tiny, tmp_path):
    rng = np.random.default_rng(3)
    values = [None, 0, 1, -1, 2**64, 1.5, np.nan, "x", "1/0", (0, 1), (1, 1), [], {}, object(), np.int64(1), True,
              str(tiny["config"]), {"scenes": 1}, {"part": None}, {"views": [1]}, tmp_path / "f"]
    g = binsynth.Generator(tiny["config"], seed=11, threads=1)
    allowed = (TypeError, ValueError, IndexError, OverflowError)
    for _ in range(150):
        a, b, c = (values[rng.integers(len(values))] for _ in range(3))
        for call in (lambda: binsynth.Generator(a, seed=b, threads=c), lambda: g.scene(a),
                     lambda: binsynth.generate(tiny["config"], tmp_path / "gen", seed=a, shard=b, only_scene=c, threads=1),
                     lambda: binsynth.load_config(a), lambda: binsynth.write_bop(a, tmp_path / "w")):
            try:
                call()
            except allowed:  # ConfigError is a ValueError
                pass
