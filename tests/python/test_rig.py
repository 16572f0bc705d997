# A camera rig written in BOP's multi-sensor layout, read back with readers written here from the
# format (json, pypng, OpenCV for TIFF): every sensor's files are there and well formed; every
# instance is one object in one world seen by all sensors; its world pose, projected into each
# sensor with that sensor's K (and distortion), covers its mask there; validate, finalize, resume,
# shards and the Python API agree.
import json
import pathlib
import shutil

import numpy as np
import pytest

import binsynth
from conftest import MODELS, dataset_of, load_json, read_ply, read_png, run_cli, tree_bytes

cv2 = pytest.importorskip("cv2")  # python3-opencv (scripts/setup --tests): reads the TIFFs

RIG = """\
seed: 5
scenes: 3
views: 2
name: rigtest
part: {{mesh: {models}/channel.ply, units: mm, material: grey_abs, obj_id: 1}}
count: [6, 9]
bin: {{inner_size: [140, 110, 60], wall: 6, material: blue_bin}}
camera:
  cap_angle_deg: 10
  height_mm: [330, 360]
  azimuth_deg: [-15, 15]
  rig:
    - {{name: main, resolution: [160, 120], fov_deg: 50, modalities: [rgb, depth], formats: {{rgb: png}}}}
    - name: mono
      resolution: [144, 112]
      intrinsics: {{fx: 170, fy: 171, cx: 71.3, cy: 55.6}}
      modalities: [gray, depth]
      rig_from_sensor: {{t: [60, 0, 0], euler_xyz_deg: [0, -6, 0]}}
      formats: {{gray: tif, gray_bits: 16, depth: tif}}
      depth_scale: 0.05
    - name: side3
      resolution: [128, 96]
      fov_deg: 55
      distortion: [-0.05, 0.01, 0, 0, 0]
      modalities: [gray]
      rig_from_sensor: {{t: [-70, 15, 0], euler_xyz_deg: [2, 7, 0]}}
lights: {{count: [1, 1], intensity: [5, 8]}}
render: {{spp: 2, max_bounces: 2}}
"""
SENSORS = {"main": ("rgb", ".png"), "mono": ("gray", ".tif"), "side3": ("gray", ".png")}


def read_image(path):
    return read_png(path) if str(path).endswith(".png") else cv2.imread(str(path), cv2.IMREAD_UNCHANGED)


def rigid(R9, t3):
    T = np.eye(4)
    T[:3, :3] = np.array(R9, dtype=float).reshape(3, 3)
    T[:3, 3] = t3
    return T


def silhouette(verts, tris, cam_from_model, cam, w, h):
    """The posed model rasterised triangle by triangle with K and OpenCV's distortion model."""
    K = np.array(cam["cam_K"], dtype=float).reshape(3, 3)
    dist = np.array(cam.get("cam_dist", [0, 0, 0, 0, 0]), dtype=float)
    R, t = cam_from_model[:3, :3], cam_from_model[:3, 3]
    uv, _ = cv2.projectPoints(verts, cv2.Rodrigues(R)[0], t, K, dist)
    uv = uv.reshape(-1, 2)
    img = np.zeros((h, w), bool)
    for a, b, c in uv[tris]:  # pixel centres (integer coordinates) inside each triangle
        x0, x1 = max(0, int(np.floor(min(a[0], b[0], c[0])))), min(w - 1, int(np.ceil(max(a[0], b[0], c[0]))))
        y0, y1 = max(0, int(np.floor(min(a[1], b[1], c[1])))), min(h - 1, int(np.ceil(max(a[1], b[1], c[1]))))
        if x1 < x0 or y1 < y0:
            continue
        X, Y = np.meshgrid(np.arange(x0, x1 + 1), np.arange(y0, y1 + 1))
        e = [(q[0] - p[0]) * (Y - p[1]) - (q[1] - p[1]) * (X - p[0]) for p, q in ((a, b), (b, c), (c, a))]
        inside = ((e[0] >= 0) & (e[1] >= 0) & (e[2] >= 0)) | ((e[0] <= 0) & (e[1] <= 0) & (e[2] <= 0))
        img[y0:y1 + 1, x0:x1 + 1] |= inside
    return img


@pytest.fixture(scope="module")
def rig(tmp_path_factory):
    d, cfg = dataset_of(tmp_path_factory, "rig", RIG)
    return {"dir": d, "config": cfg, "out": d / "out"}


def test_multi_sensor_files(rig):
    out = rig["out"]
    record = load_json(out / "binsynth_dataset.json")
    assert [s["name"] for s in record["sensors"]] == list(SENSORS)
    assert not (out / "camera.json").exists() and not (out / "coco_annotations.json").exists()
    for s, (kind, ext) in SENSORS.items():
        cam = load_json(out / f"camera_{s}.json")
        entry = next(e for e in record["sensors"] if e["name"] == s)
        assert (cam["width"], cam["height"]) == (entry["width"], entry["height"])
        coco = load_json(out / f"coco_annotations_{s}.json")
        assert len(coco["images"]) == 3 * 2
        for im in coco["images"]:
            assert (out / im["file_name"]).is_file() and im["file_name"].split("/")[2] == f"{kind}_{s}"
    for k in range(3):
        sd = out / "train_pbr" / f"{k:06d}"
        assert not (sd / "scene_gt.json").exists() and not (sd / "rgb").exists()
        for s, (kind, ext) in SENSORS.items():
            for f in ("scene_camera", "scene_gt", "scene_gt_info", "scene_gt_coco"):
                assert (sd / f"{f}_{s}.json").is_file()
            cam = load_json(sd / f"scene_camera_{s}.json")
            for v in ("0", "1"):
                img = read_image(sd / f"{kind}_{s}" / f"{int(v):06d}{ext}")
                w, h = load_json(out / f"camera_{s}.json")["width"], load_json(out / f"camera_{s}.json")["height"]
                assert img.shape[:2] == (h, w)
                if s == "main":
                    assert img.ndim == 3 and img.shape[2] == 3 and img.dtype == np.uint8
                else:
                    assert img.ndim == 2 and img.dtype == (np.uint16 if s == "mono" else np.uint8)
                has_depth = s != "side3"
                assert (sd / f"depth_{s}").is_dir() == has_depth
                if has_depth:
                    dext = ".tif" if s == "mono" else ".png"
                    depth = read_image(sd / f"depth_{s}" / f"{int(v):06d}{dext}")
                    assert depth.dtype == np.uint16 and depth.shape == (h, w)
                    assert cam[v]["depth_scale"] == (0.05 if s == "mono" else pytest.approx(0.1))
    assert load_json(out / "camera_side3.json")["cx"] == pytest.approx(63.5)


def test_one_world_and_masks_in_every_sensor(rig):
    out = rig["out"]
    verts, tris = read_ply(out / "models" / "obj_000001.ply")
    checked = 0
    for k in range(3):
        sd = out / "train_pbr" / f"{k:06d}"
        cams = {s: load_json(sd / f"scene_camera_{s}.json") for s in SENSORS}
        gts = {s: load_json(sd / f"scene_gt_{s}.json") for s in SENSORS}
        infos = {s: load_json(sd / f"scene_gt_info_{s}.json") for s in SENSORS}
        for v in ("0", "1"):
            # The world pose of each instance from the first sensor's files ...
            w2c0 = rigid(cams["main"][v]["cam_R_w2c"], cams["main"][v]["cam_t_w2c"])
            world = [np.linalg.inv(w2c0) @ rigid(g["cam_R_m2c"], g["cam_t_m2c"]) for g in gts["main"][v]]
            for s in SENSORS:
                cam = cams[s][v]
                w2c = rigid(cam["cam_R_w2c"], cam["cam_t_w2c"])
                assert len(gts[s][v]) == len(world)
                w, h = load_json(out / f"camera_{s}.json")["width"], load_json(out / f"camera_{s}.json")["height"]
                for g, (entry, info) in enumerate(zip(gts[s][v], infos[s][v])):
                    # ... is the same object in this sensor's scene_gt ...
                    mine = rigid(entry["cam_R_m2c"], entry["cam_t_m2c"])
                    assert np.allclose(w2c @ world[g], mine, atol=1e-6)
                    # ... and, projected with this sensor's K, is its mask there.
                    amodal = read_png(sd / f"mask_{s}" / f"{int(v):06d}_{g:06d}.png") > 0
                    visib = read_png(sd / f"mask_visib_{s}" / f"{int(v):06d}_{g:06d}.png") > 0
                    assert not (visib & ~amodal).any()
                    assert int(visib.sum()) == info["px_count_visib"]
                    mine_sil = silhouette(verts, tris, w2c @ world[g], cam, w, h)
                    if amodal.sum() >= 30:
                        iou = (mine_sil & amodal).sum() / (mine_sil | amodal).sum()
                        assert iou > 0.95, (k, v, s, g, iou)  # the distorted sensor: straight edges between projected vertices
                        checked += 1
    assert checked > 50


def test_validate_finalize_resume_shards(rig, tmp_path):
    out = rig["out"]
    assert run_cli("validate", out).returncode == 0
    before = tree_bytes(out)
    # finalize rewrites each sensor's dataset COCO, byte for byte.
    (out / "coco_annotations_mono.json").unlink()
    run_cli("finalize", out)
    assert tree_bytes(out) == before
    # One sensor's completion marker gone: that scene is incomplete, validate says so, and the
    # same command remakes it with the same bytes.
    (out / "train_pbr" / "000001" / "scene_gt_coco_side3.json").unlink()
    r = run_cli("validate", out, check=False)
    assert r.returncode != 0 and "000001" in r.stdout + r.stderr
    run_cli("generate", rig["config"], "--out", out)
    assert tree_bytes(out) == before
    # Two shards into another folder: the same bytes as one run.
    for i in range(2):
        run_cli("generate", rig["config"], "--out", tmp_path / "sharded", "--shard", f"{i}/2")
    assert tree_bytes(tmp_path / "sharded") == before
    # A damaged grey image is found.
    damaged = tmp_path / "damaged"
    shutil.copytree(out, damaged)
    f = damaged / "train_pbr" / "000000" / "gray_mono" / "000001.tif"
    f.write_bytes(f.read_bytes()[:200])
    r = run_cli("validate", damaged, check=False)
    assert r.returncode != 0 and "gray_mono" in r.stdout + r.stderr
    # A pose moved in one sensor only breaks the one world.
    moved = tmp_path / "moved"
    shutil.copytree(out, moved)
    gtf = moved / "train_pbr" / "000002" / "scene_gt_side3.json"
    gt = load_json(gtf)
    gt["0"][0]["cam_t_m2c"][0] += 0.5
    gtf.write_text(json.dumps(gt))
    r = run_cli("validate", moved, check=False)
    assert r.returncode != 0 and "one world" in r.stdout + r.stderr


def test_report_shows_every_sensor(rig, tmp_path):
    run_cli("report", rig["out"], "--out", tmp_path / "rep", "--views", "9")
    html = (tmp_path / "rep" / "index.html").read_text()
    for s in SENSORS:
        assert "sensor " + s in html
    assert "valid" in html


def test_python_views_equal_the_files(rig):
    g = binsynth.Generator(binsynth.load_config(rig["config"]), threads=2)
    scene = g.scene(2)
    assert scene.sensors == list(SENSORS)
    sd = rig["out"] / "train_pbr" / "000002"
    for v in range(2):
        main, mono, side = scene.view(v, "main"), scene.view(v, "mono"), scene.view(v, 2)
        assert main.gray is None and mono.rgb is None and side.depth is None
        assert np.array_equal(main.rgb, read_png(sd / "rgb_main" / f"{v:06d}.png"))
        assert np.array_equal(mono.gray, read_image(sd / "gray_mono" / f"{v:06d}.tif"))
        assert np.array_equal(side.gray, read_png(sd / "gray_side3" / f"{v:06d}.png"))
        depth = read_image(sd / "depth_mono" / f"{v:06d}.tif").astype(np.float64)
        assert np.all(np.abs(mono.depth / mono.depth_scale - depth) <= 0.5 + 1e-6)
        assert mono.depth_scale == 0.05 and mono.sensor == "mono"
        cams = load_json(sd / "scene_camera_side3.json")
        assert np.allclose(side.cam_K.ravel(), cams[str(v)]["cam_K"])
    with pytest.raises(KeyError):
        scene.view(0, "nope")


def test_torch_samples_of_one_sensor(rig):
    bt = pytest.importorskip("binsynth.torch")  # python3-torch
    ds = bt.IterableDataset(str(rig["config"]), scenes=[0], threads=1, sensor="mono")
    samples = list(ds)
    assert len(samples) == 2 and "rgb" not in samples[0] and samples[0]["gray"].shape == (112, 144)
    tif = read_image(rig["out"] / "train_pbr" / "000000" / "gray_mono" / "000001.tif")
    assert np.array_equal(samples[1]["gray"].numpy(), tif.astype(np.int32))


BAD = [
    ("dup", "    - {name: main, resolution: [32, 24], fov_deg: 50}\n    - {name: main, resolution: [32, 24], fov_deg: 50}\n",
     "sensor name 'main' is already used"),
    ("badname", "    - {name: Main-1, resolution: [32, 24], fov_deg: 50}\n", "must be 1-32 characters of [a-z0-9_]"),
    ("modality", "    - {name: a, resolution: [32, 24], fov_deg: 50, modalities: [rgb, aolp]}\n", "unknown modality 'aolp'"),
    ("notrigid", "    - {name: a, resolution: [32, 24], fov_deg: 50, rig_from_sensor: {R: [1, 0, 0, 0, 2, 0, 0, 0, 1]}}\n", "not a rotation matrix"),
    ("format", "    - {name: a, resolution: [32, 24], fov_deg: 50, formats: {depth: jpg}}\n", "depth is written as 16-bit png or tif"),
    ("grayjpg", "    - {name: a, resolution: [32, 24], fov_deg: 50, modalities: [gray], formats: {gray: jpg}}\n", "gray is written as png or tif"),
    ("nodepth", "    - {name: a, resolution: [32, 24], fov_deg: 50, modalities: [gray], depth_scale: 0.1}\n", "depth_scale for a sensor without the depth"),
    ("infoname", "    - {name: info, resolution: [32, 24], fov_deg: 50}\n", "would make scene_gt_info.json read as"),
]


def test_camera_keys_beside_a_rig_and_bad_funnels_are_refused(tmp_path):
    base = f"part: {{mesh: {MODELS}/channel.ply, material: grey_abs}}\ncount: [3, 3]\n"
    cases = {
        "beside": (base + "bin: {inner_size: [140, 110, 60]}\ncamera:\n  preset: realsense_d435_640x480\n  rig:\n"
                   "    - {name: a, resolution: [32, 24], fov_deg: 50}\n", "camera.preset: preset goes into each sensor of camera.rig"),
        "nofloor": (base + "bin: {inner_size: [140, 110, 60], wall_slope_deg: 45}\n", "leave no floor"),
    }
    for name, (text, message) in cases.items():
        cfg = tmp_path / f"{name}.yaml"
        cfg.write_text(text)
        r = run_cli("generate", cfg, "--out", tmp_path / "out", check=False)
        assert r.returncode == 2 and f"{name}.yaml:" in r.stderr and message in r.stderr, r.stderr
        assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("name,rig_text,message", BAD)
def test_bad_rig_is_refused(tmp_path, name, rig_text, message):
    cfg = tmp_path / f"{name}.yaml"
    cfg.write_text(f"part: {{mesh: {MODELS}/channel.ply, material: grey_abs}}\ncount: [3, 3]\nbin: {{inner_size: [140, 110, 60]}}\n"
                   f"camera:\n  rig:\n{rig_text}")
    r = run_cli("generate", cfg, "--out", tmp_path / "out", check=False)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    assert f"{name}.yaml:" in line and message in line, line
    assert not (tmp_path / "out").exists()


SCENE_OBJECTS = """\
objects:
  - {{name: bin, primitive: {{type: bin, inner_size: [200, 150, 60], wall: 5}}, material: blue_bin}}
  - {{name: wedge, mesh: {src}/tests/scenes/wedge.obj, units: cm, material: grey_abs, obj_id: 1, pose: {{t: [10, -5, 0], axis_angle_deg: [0, 0, 1, 35]}}}}
  - {{name: lid, primitive: {{type: box, size: [30, 30, 5]}}, material: cardboard, obj_id: 2, pose: {{t: [0, -5, 32.5], euler_xyz_deg: [8, 0, 0]}}}}
lights:
  - {{type: point, position: [100, -150, 400], intensity: 1.5}}
render: {{spp: 4, max_bounces: 2}}
"""


def euler_xyz(deg):
    rx, ry, rz = np.radians(deg)
    X = np.array([[1, 0, 0], [0, np.cos(rx), -np.sin(rx)], [0, np.sin(rx), np.cos(rx)]])
    Y = np.array([[np.cos(ry), 0, np.sin(ry)], [0, 1, 0], [-np.sin(ry), 0, np.cos(ry)]])
    Z = np.array([[np.cos(rz), -np.sin(rz), 0], [np.sin(rz), np.cos(rz), 0], [0, 0, 1]])
    return Z @ Y @ X  # x first, then y, then z, about fixed axes


def test_render_command_rig(tmp_path):
    from conftest import SRC
    objects = SCENE_OBJECTS.format(src=SRC)
    pose = "pose: {cam_R_w2c: [1, 0, 0, 0, -1, 0, 0, 0, -1], cam_t_w2c: [0, 0, 250]}"
    (tmp_path / "rig.yaml").write_text(
        "camera:\n  " + pose + "\n  rig:\n"
        "    - {name: a, resolution: [128, 96], fov_deg: 60}\n"
        "    - {name: b, resolution: [96, 80], fov_deg: 50, modalities: [gray, depth], rig_from_sensor: {t: [40, 0, 0], euler_xyz_deg: [0, -9, 0]},"
        " formats: {gray_bits: 16}}\n" + objects)
    (tmp_path / "single.yaml").write_text("camera:\n  resolution: [128, 96]\n  fov_deg: 60\n  " + pose + "\n" + objects)
    # Sensor b on its own: the camera at worldFromRig * rigFromSensor, computed here.
    w2c_rig = rigid([1, 0, 0, 0, -1, 0, 0, 0, -1], [0, 0, 250])
    rig_from_b = np.eye(4)
    rig_from_b[:3, :3], rig_from_b[:3, 3] = euler_xyz([0, -9, 0]), [40, 0, 0]
    w2c_b = np.linalg.inv(np.linalg.inv(w2c_rig) @ rig_from_b)
    (tmp_path / "b_alone.yaml").write_text(
        "camera:\n  resolution: [96, 80]\n  fov_deg: 50\n  pose: {cam_R_w2c: %s, cam_t_w2c: %s}\n" % (list(w2c_b[:3, :3].ravel()), list(w2c_b[:3, 3])) + objects)
    for name in ("rig", "single", "b_alone"):
        run_cli("render", tmp_path / f"{name}.yaml", "--out", tmp_path / f"out_{name}")
    rig, single, alone = tmp_path / "out_rig", tmp_path / "out_single", tmp_path / "out_b_alone"
    # The first sensor draws a single camera's streams: the same bytes as the scene without a rig.
    a_files = tree_bytes(rig / "a")
    assert a_files.keys() == tree_bytes(single).keys()
    for f, data in tree_bytes(single).items():
        if f != "gt.json":
            assert a_files[f] == data, f
    # Sensor b: a grey image (16-bit), no RGB; its exact ground truth is the lone camera's.
    assert not (rig / "b" / "rgb.png").exists()
    assert read_png(rig / "b" / "gray.png").dtype.itemsize == 2 and read_png(rig / "b" / "gray.png").shape == (80, 96)
    gb, ga = load_json(rig / "b" / "gt.json"), load_json(alone / "gt.json")
    assert gb["sensor_name"] == "b"
    assert np.allclose(gb["cam_R_w2c"], ga["cam_R_w2c"], atol=1e-9) and np.allclose(gb["cam_t_w2c"], ga["cam_t_w2c"], atol=1e-6)
    for i, (x, y) in enumerate(zip(gb["instances"], ga["instances"])):
        assert np.allclose(x["cam_t_m2c"], y["cam_t_m2c"], atol=1e-6)
        if x["annotated"]:
            name = f"{i:06d}.png"
            assert np.array_equal(read_png(rig / "b" / "mask_visib" / name), read_png(alone / "mask_visib" / name))
            assert x["px_count_visib"] == y["px_count_visib"] > 0
    assert np.array_equal(read_png(rig / "b" / "depth.png"), read_png(alone / "depth.png"))
