# Pose hypotheses: render_depth against the CLI's depth of a part shown alone, score_poses
# against the study's e_i written out here from render_depth's output, `binsynth score` against
# score_poses, and bad arguments.
import os

os.environ.setdefault("OPENCV_IO_ENABLE_OPENEXR", "1")
import cv2  # noqa: E402  (EXR reader for the CLI's depth.exr)
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import binsynth  # noqa: E402
from conftest import MODELS, load_json, run_cli  # noqa: E402

PLATE = MODELS / "plate.ply"
W, H = 640, 480
K = np.array([[615.0, 0, 319.5], [0, 615.3, 239.5], [0, 0, 1]])


def rot(axis, deg):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    a = np.radians(deg)
    x = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(a) * x + (1 - np.cos(a)) * x @ x


def hypotheses(n, seed=0):
    rng = np.random.default_rng(seed)
    poses = []
    for _ in range(n):
        R = rot(rng.normal(size=3), rng.uniform(0, 180))
        t = np.array([rng.uniform(-40, 40), rng.uniform(-30, 30), rng.uniform(280, 320)])
        poses.append((R, t))
    return poses


def test_render_depth_equals_the_cli_depth_of_the_part_alone(tmp_path):
    scene = tmp_path / "alone.yaml"
    scene.write_text(f"""\
camera:
  resolution: [{W}, {H}]
  intrinsics: {{fx: 615, fy: 615.3, cx: 319.5, cy: 239.5}}
  pose: {{cam_R_w2c: [1, 0, 0, 0, -1, 0, 0, 0, -1], cam_t_w2c: [0, 0, 300]}}
objects:
  - {{name: plate, mesh: {PLATE}, units: mm, material: grey_abs, obj_id: 1, pose: {{t: [12, -7, 4], axis_angle_deg: [1, 2, 0.5, 70]}}}}
lights:
  - {{type: environment, color: [1, 1, 1], intensity: 1}}
render: {{spp: 1}}
""")
    run_cli("render", scene, "--out", tmp_path / "out", "--spp", 1)
    gt = load_json(tmp_path / "out" / "gt.json")
    inst = gt["instances"][0] if "instances" in gt else gt["objects"][0]
    R = np.array(inst["cam_R_m2c"]).reshape(3, 3)
    t = np.array(inst["cam_t_m2c"])
    cli = cv2.imread(str(tmp_path / "out" / "depth.exr"), cv2.IMREAD_ANYDEPTH)
    assert cli is not None and cli.shape == (H, W)
    mine = binsynth.render_depth(binsynth.Model(str(PLATE)), [(R, t)], K, (W, H))
    assert mine.shape == (1, H, W) and mine.dtype == np.float32
    hit = cli > 0
    assert hit.sum() > 1000
    # Same rays through the same triangles: the same pixels, the same depth to float rounding.
    assert np.mean((mine[0] > 0) != hit) < 2e-4
    both = hit & (mine[0] > 0)
    assert np.max(np.abs(mine[0][both] - cli[both])) < 1e-3
    # A path, an (N, 4, 4) array and one pose give the same images.
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    assert np.array_equal(binsynth.render_depth(str(PLATE), T[None], K, (W, H)), mine)


def reference_scores(observed, mask, depths, margin):
    """eq. 5.2 written out: A1 = mask, A2 = |O - Ob| < m, A3 = Ob > 0."""
    out = []
    for ob in depths:
        a3 = ob > 0
        diff = np.abs(observed.astype(np.float64) - ob.astype(np.float64))
        a = mask & (diff < margin) & a3
        e, n = diff[a].sum(), int(a.sum())
        out.append((e, n, e / n if n else np.inf, n / a3.sum() if a3.sum() else 0.0))
    return out


def test_score_poses_is_the_studys_e_i():
    model = binsynth.Model(str(PLATE))
    poses = hypotheses(40, seed=1)
    truth = [poses[0]]
    observed = binsynth.render_depth(model, truth, K, (W, H))[0]
    rng = np.random.default_rng(2)
    observed = np.where(observed > 0, observed + rng.normal(0, 1.5, observed.shape).astype(np.float32), 0).astype(np.float32)
    rows = np.nonzero((observed > 0).any(axis=1))[0]
    observed[rows[0] + 5 : rows[0] + 9, :] = 0  # a band without depth
    mask = observed > 0
    cols = np.nonzero(mask.any(axis=0))[0]
    mask[:, : int(np.median(cols))] = False  # the predicted mask covers part of it
    depths = binsynth.render_depth(model, poses, K, (W, H))
    s = binsynth.score_poses(observed, mask, model, poses, K, 10.0)
    ref = reference_scores(observed, mask, depths, 10.0)
    for i, (e, n, mean, overlap) in enumerate(ref):
        assert s["n"][i] == n
        assert s["e"][i] == pytest.approx(e, rel=1e-9, abs=1e-9)
        assert s["mean"][i] == pytest.approx(mean, rel=1e-9) if n else np.isinf(s["mean"][i])
        assert s["overlap"][i] == pytest.approx(overlap, rel=1e-12)
    assert s["n"][0] > 0 and np.argmin(np.where(s["overlap"] > 0.3, s["mean"], np.inf)) == 0


def test_the_score_cli_gives_score_poses(tmp_path):
    import png
    model = binsynth.Model(str(PLATE))
    poses = hypotheses(12, seed=3)
    observed = binsynth.render_depth(model, [poses[0]], K, (W, H))[0]
    depth16 = np.round(observed / 0.1).astype(np.uint16)
    mask = (depth16 > 0).astype(np.uint8) * 255
    png.from_array(depth16, "L;16").save(str(tmp_path / "depth.png"))
    png.from_array(mask, "L").save(str(tmp_path / "mask.png"))
    lines = ["scene_id,im_id,obj_id,score,R,t,time"]
    for R, t in poses:
        lines.append("1,0,1,0.5,{},{},-1".format(" ".join("%.17g" % x for x in R.ravel()), " ".join("%.17g" % x for x in t)))
    lines.append("1,1,1,0.5,{},{},-1".format(" ".join("%.17g" % x for x in poses[0][0].ravel()), "0 0 300"))  # another image
    (tmp_path / "poses.csv").write_text("\n".join(lines) + "\n")
    run_cli("score", "--model", PLATE, "--depth", tmp_path / "depth.png", "--depth-scale", 0.1, "--mask", tmp_path / "mask.png",
            "--K", "615 615.3 319.5 239.5", "--poses", tmp_path / "poses.csv", "--margin", 10, "--im-id", 0, "--out", tmp_path / "s.csv")
    rows = (tmp_path / "s.csv").read_text().splitlines()
    assert rows[0] == "scene_id,im_id,obj_id,score,R,t,time,e,n,mean,overlap" and len(rows) == 13
    s = binsynth.score_poses((depth16 * 0.1).astype(np.float32), mask > 0, model, poses, K, 10)  # the CLI: depth * scale in double, then float
    for i, row in enumerate(rows[1:]):
        f = row.split(",")
        assert int(f[8]) == s["n"][i]
        assert float(f[7]) == pytest.approx(s["e"][i], rel=1e-8)
        assert float(f[10]) == pytest.approx(s["overlap"][i], rel=1e-8)
    # Bad input: one line naming the file:line:col and field, exit 2, nothing written.
    bad = tmp_path / "bad.csv"
    bad.write_text("1,0,1,0.5,1 0 0 0 1 0 0 0 2,0 0 300,-1\n")
    r = run_cli("score", "--model", PLATE, "--depth", tmp_path / "depth.png", "--depth-scale", 0.1, "--mask", tmp_path / "mask.png",
                "--K", "615 615.3 319.5 239.5", "--poses", bad, "--margin", 10, "--out", tmp_path / "bad_out.csv", check=False)
    assert r.returncode == 2 and "bad.csv:1:11: R: R is not a rotation" in r.stderr and r.stderr.count("error") == 1
    assert not (tmp_path / "bad_out.csv").exists()
    bad.write_text("1,0,1,0.5,1 0 0 0 1 0 0 0 1,0 0 nan,-1\n")
    r = run_cli("score", "--model", PLATE, "--depth", tmp_path / "depth.png", "--depth-scale", 0.1, "--mask", tmp_path / "mask.png",
                "--K", "615 615.3 319.5 239.5", "--poses", bad, "--margin", 10, "--out", tmp_path / "bad_out.csv", check=False)
    assert r.returncode == 2 and "bad.csv:1:" in r.stderr and ": t:" in r.stderr


def test_bad_arguments_raise_type_and_value_errors():
    model = binsynth.Model(str(PLATE))
    good = hypotheses(2)
    obs = np.zeros((H, W), np.float32)
    mask = np.zeros((H, W), bool)
    cases = [
        (lambda: binsynth.render_depth(model, good, K[:2], (W, H)), ValueError, "K"),
        (lambda: binsynth.render_depth(model, good, np.array([["a"] * 3] * 3), (W, H)), TypeError, "K"),
        (lambda: binsynth.render_depth(model, good, K, (W, 0)), ValueError, "size"),
        (lambda: binsynth.render_depth(model, good, K, "640x480"), TypeError, "size"),
        (lambda: binsynth.render_depth(model, [(np.eye(3) * 2, [0, 0, 300])], K, (W, H)), ValueError, "poses\\[0\\]"),
        (lambda: binsynth.render_depth(model, [(np.diag([1, 1, -1.0]), [0, 0, 300])], K, (W, H)), ValueError, "reflection"),
        (lambda: binsynth.render_depth(model, [(np.eye(3), [0, 0])], K, (W, H)), ValueError, "t must"),
        (lambda: binsynth.render_depth(model, [(np.eye(3), [0, 0, np.nan])], K, (W, H)), ValueError, "non-finite"),
        (lambda: binsynth.render_depth(model, np.zeros((2, 3, 4)), K, (W, H)), ValueError, "N, 4, 4"),
        (lambda: binsynth.render_depth(model, "poses", K, (W, H)), TypeError, "poses"),
        (lambda: binsynth.render_depth(42, good, K, (W, H)), TypeError, "model"),
        (lambda: binsynth.render_depth("/no/such.ply", good, K, (W, H)), binsynth.ConfigError, "such.ply"),
        (lambda: binsynth.Model(str(PLATE), units="inch"), ValueError, "units"),
        (lambda: binsynth.score_poses(obs.tolist(), mask, model, good, K, 5), TypeError, "observed_depth"),
        (lambda: binsynth.score_poses(obs, mask[:10], model, good, K, 5), ValueError, "predicted_mask"),
        (lambda: binsynth.score_poses(obs, mask.astype(np.float32), model, good, K, 5), TypeError, "predicted_mask"),
        (lambda: binsynth.score_poses(obs[None], mask, model, good, K, 5), ValueError, "observed_depth"),
        (lambda: binsynth.score_poses(obs, mask, model, good, K, -1), ValueError, "margin"),
        (lambda: binsynth.score_poses(obs, mask, model, good, K, "5"), TypeError, "margin"),
    ]
    for call, err, text in cases:
        with pytest.raises(err, match=text):
            call()
    assert binsynth.render_depth(model, [], K, (W, H)).shape == (0, H, W)


def test_a_fuzz_over_the_arguments_never_crashes():
    model = binsynth.Model(str(PLATE))
    rng = np.random.default_rng(7)
    values = [None, 0, -1, 1.5, np.nan, np.inf, "x", b"x", [], [[]], (1, 2), {}, object(), np.zeros(0), np.zeros((3, 3)),
              np.eye(4)[None], np.full((1, 4, 4), np.nan), K, (W, H), (2**40, 2), (-5, 3), np.zeros((H, W)), np.zeros((H, W), bool),
              [(np.eye(3), [0, 0, 300])], [(np.eye(3), [0, 0, -300])], [(np.eye(3), [0, 0, 1e30])]]
    for size in ((2**40, 2), (2**70, 1), (-1, 5), (np.int64(64), np.uint8(48)), (64.0, 48)):
        try:
            binsynth.render_depth(model, [(np.eye(3), [0, 0, 300])], K, size)
        except (TypeError, ValueError):
            pass
    for _ in range(400):
        args = [values[rng.integers(len(values))] for _ in range(4)]
        try:
            binsynth.render_depth(model, args[0], args[1], args[2])
        except (TypeError, ValueError, OverflowError):
            pass
        try:
            binsynth.score_poses(args[0], args[1], model, args[2], args[3], 5.0)
        except (TypeError, ValueError, OverflowError):
            pass
