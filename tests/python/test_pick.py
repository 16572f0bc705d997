# Pick labels written by generate, checked with readers written here: every rests_on pair touches
# (within 1 mm) on the posed render meshes (the models/ PLYs, densely sampled); every suction point
# projects into its instance's mask_visib, at the depth image's value there; free and layer agree
# with the graph; grasps are rigid frames whose jaws close inside the gripper's range; the labels
# are the same bytes on 1 and 2 threads, and the Python API returns them.
import numpy as np
import pytest

import binsynth
from conftest import MODELS, dataset_of, load_json, read_ply, read_png, run_cli

PICK = """\
seed: 9
scenes: 2
views: 2
name: picktest
parts:
  - {{mesh: {models}/channel.ply, units: mm, material: grey_abs, obj_id: 1, count: [18, 22]}}
  - {{mesh: {models}/plate.ply, units: mm, material: grey_abs, obj_id: 2, count: [8, 10]}}
bin: {{inner_size: [120, 100, 60], wall: 6, material: blue_bin}}
camera: {{resolution: [320, 240], intrinsics: {{fx: 300, fy: 300, cx: 159.5, cy: 119.5}}, cap_angle_deg: 15, height_mm: [260, 300]}}
render: {{spp: 1, max_bounces: 1}}
output: {{depth_scale: 0.05}}
pick: {{suction: {{cup_diameter_mm: 6, top_k: 4}}, gripper: {{width_mm: [2, 30], top_k: 3}}}}
"""


def dense_samples(v, f, spacing=0.4):
    """Points on every triangle on a barycentric grid at most about `spacing` mm apart."""
    pts = [v]
    for tri in v[f]:
        n = int(np.ceil(max(np.linalg.norm(tri[1] - tri[0]), np.linalg.norm(tri[2] - tri[1]), np.linalg.norm(tri[0] - tri[2])) / spacing))
        i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
        keep = i + j <= n
        a, b = i[keep] / n, j[keep] / n
        pts.append((1 - a - b)[:, None] * tri[0] + a[:, None] * tri[1] + b[:, None] * tri[2])
    return np.concatenate(pts)


def segment_distance(p, a, b):
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-300), 0, 1)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)


def mesh_distance(points, tri):
    """Exact distance from each point (m, 3) to a triangle soup (n, 3, 3): the plane where the
    projection falls inside the triangle, else the nearest edge."""
    p = points[:, None, :]
    a, b, c = tri[None, :, 0], tri[None, :, 1], tri[None, :, 2]
    n = np.cross(b - a, c - a)
    n = n / np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-300)
    h = ((p - a) * n).sum(-1)
    q = p - h[..., None] * n
    inside = np.ones(h.shape, bool)
    for u, w in ((a, b), (b, c), (c, a)):
        inside &= (np.cross(w - u, q - u) * n).sum(-1) >= -1e-12
    d = np.where(inside, np.abs(h), np.inf)
    for u, w in ((a, b), (b, c), (c, a)):
        d = np.minimum(d, segment_distance(p, u, w))
    return d.min(1)


def pile_layers(above):
    """Layers as docs/pick.md defines them: parts that reach each other through rests_on share a
    group; a group nothing outside rests on is layer 0, else 1 + the largest layer above it."""
    n = len(above)
    reach = [set() for _ in range(n)]
    for i in range(n):
        todo = list(above[i])
        while todo:
            j = todo.pop()
            if j not in reach[i]:
                reach[i].add(j)
                todo.extend(above[j])
    same = lambda i, j: i == j or (j in reach[i] and i in reach[j])
    memo = {}

    def layer(i):
        if i not in memo:
            memo[i] = 0
            outside = [a for a in reach[i] if not same(i, a)]
            memo[i] = max((layer(a) + 1 for a in outside), default=0) if outside else 0
        return memo[i]
    return [layer(i) for i in range(n)]


def pose(e):
    T = np.eye(4)
    T[:3, :3] = np.array(e["cam_R_m2c"]).reshape(3, 3)
    T[:3, 3] = e["cam_t_m2c"]
    return T


@pytest.fixture(scope="module")
def picked(tmp_path_factory):
    d, cfg = dataset_of(tmp_path_factory, "pick", PICK, "--threads", 2)
    run_cli("--threads", 1, "generate", cfg, "--out", d / "one")
    return {"config": cfg, "out": d / "out", "one": d / "one"}


def test_pick_labels_hold_on_the_files(picked):
    out = picked["out"]
    models = {k: read_ply(out / "models" / f"obj_{k:06d}.ply") for k in (1, 2)}
    samples = {k: dense_samples(*models[k]) for k in models}
    touching = suction_points = grasps = free = 0
    for k in range(2):
        sd = out / "train_pbr" / f"{k:06d}"
        pick, gts, cams = load_json(sd / "scene_pick.json"), load_json(sd / "scene_gt.json"), load_json(sd / "scene_camera.json")
        for v in ("0", "1"):
            entries, gt, cam = pick[v], gts[v], cams[v]
            assert len(entries) == len(gt)
            K = np.array(cam["cam_K"]).reshape(3, 3)
            depth = read_png(sd / "depth" / f"{int(v):06d}.png").astype(np.float64) * cam["depth_scale"]
            above = [[] for _ in gt]
            for g, e in enumerate(entries):
                for r in e["rests_on"]:
                    if isinstance(r, str):
                        assert r in ("bin", "floor", "distractor")
                        continue
                    above[r].append(g)
                    # The two posed meshes touch: points of A within 1 mm of B's triangles (B's frame).
                    b_from_a = np.linalg.inv(pose(gt[r])) @ pose(gt[g])
                    a_pts = samples[gt[g]["obj_id"]]
                    a_in_b = (b_from_a[:3, :3] @ a_pts.T).T + b_from_a[:3, 3]
                    vb, fb = models[gt[r]["obj_id"]]
                    near = a_in_b[np.all((a_in_b >= vb.min(0) - 1) & (a_in_b <= vb.max(0) + 1), axis=1)]
                    assert len(near), (k, v, g, r)
                    # Nearest to B's triangle centres first, in chunks, until one is within 1 mm.
                    centres = vb[fb].mean(1)
                    order = np.argsort(np.min(((near[:, None, :] - centres[None, ::4, :]) ** 2).sum(-1), axis=1))
                    gap = np.inf
                    for chunk in range(0, len(order), 256):
                        gap = min(gap, mesh_distance(near[order[chunk:chunk + 256]], vb[fb]).min())
                        if gap < 1.0:
                            break
                    assert gap < 1.0, (k, v, g, r, gap)
                    touching += 1
                visib = read_png(sd / "mask_visib" / f"{int(v):06d}_{g:06d}.png") > 0
                for s in e["suction"]:
                    p = np.array(s["point"])
                    u, w = (K @ p)[:2] / p[2]
                    x, y = int(round(u)), int(round(w))
                    assert visib[y, x], (k, v, g, p)
                    assert abs(depth[y, x] - p[2]) < 1.0, (depth[y, x], p[2])
                    assert abs(np.linalg.norm(s["normal"]) - 1) < 1e-6 and 0 < s["seal"] <= 1
                    assert np.dot(s["normal"], -p) > 0  # it faces the camera that sees it
                    suction_points += 1
                for gr in e["grasps"]:
                    R = np.array(gr["R"]).reshape(3, 3)
                    assert np.allclose(R @ R.T, np.eye(3), atol=1e-9) and abs(np.linalg.det(R) - 1) < 1e-9
                    assert 2 <= gr["width"] <= 30 and 0 < gr["score"] <= 1
                    grasps += 1
            layers = pile_layers(above)
            for g, e in enumerate(entries):
                assert e["free"] == (len(above[g]) == 0)
                assert e["layer"] == layers[g]
                free += e["free"]
            suctions = sorted((s["seal"] for e in entries for s in e["suction"]), reverse=True)
            assert suctions, "no suction point in a whole view"
    assert touching > 20 and suction_points > 40 and grasps > 5 and free > 10, (touching, suction_points, grasps, free)
    assert run_cli("validate", out).returncode == 0


def test_pick_labels_do_not_depend_on_threads_and_reach_python(picked):
    for k in range(2):
        name = f"train_pbr/{k:06d}/scene_pick.json"
        assert (picked["out"] / name).read_bytes() == (picked["one"] / name).read_bytes()
    g = binsynth.Generator(binsynth.load_config(picked["config"]), threads=2)
    view = g.scene(1).views[1]
    want = load_json(picked["out"] / "train_pbr" / "000001" / "scene_pick.json")["1"]
    got = view.pick
    assert len(got) == len(want) == len(view.gt)
    for a, b in zip(got, want):
        assert a["rests_on"] == b["rests_on"] and a["free"] == b["free"] and a["layer"] == b["layer"]
        assert len(a["suction"]) == len(b["suction"]) and len(a["grasps"]) == len(b["grasps"])
        for s, t in zip(a["suction"], b["suction"]):
            assert np.allclose(s["point"], t["point"]) and s["seal"] == pytest.approx(t["seal"])


def test_bad_pick_keys_are_refused(tmp_path):
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(PICK.format(models=MODELS).replace("width_mm: [2, 30]", "width_mm: [30, 2]"))
    r = run_cli("generate", cfg, "--out", tmp_path / "out", check=False)
    assert r.returncode == 2 and "bad.yaml:" in r.stderr and "pick.gripper.width_mm" in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()
