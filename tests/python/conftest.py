# Shared by the pytest files (run through CTest: tests/CMakeLists.txt sets BINSYNTH, SRC, WORK
# and PYTHONPATH to the build's python/ folder).
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

BINSYNTH = os.environ.get("BINSYNTH", "binsynth")
SRC = pathlib.Path(os.environ.get("SRC", pathlib.Path(__file__).resolve().parents[2]))
MODELS = SRC / "scenes" / "models"

# Two part types, distractors, a sensor with both depths and the bop19 rule: every label path.
TINY = """\
seed: 3
scenes: 3
views: 2
name: pytiny
parts:
  - {{mesh: {models}/channel.ply, units: mm, material: grey_abs, obj_id: 1, count: [5, 7]}}
  - {{mesh: {models}/plate.ply, units: mm, material: grey_abs, obj_id: 2, count: [3, 5]}}
bin: {{inner_size: [120, 100, 60], wall: 6, material: blue_bin}}
distractors: {{count: [1, 2]}}
camera: {{resolution: [160, 120], intrinsics: {{fx: 150, fy: 151, cx: 79.3, cy: 60.1}}, cap_angle_deg: 20, height_mm: [270, 330]}}
render: {{spp: 2, max_bounces: 2}}
sensor: realsense_d435
output: {{depth: both, visible_masks: {rule}, rgb_format: png}}
"""


def write_config(folder, rule="bop19", extra=""):
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "tiny.yaml"
    path.write_text(TINY.format(models=MODELS, rule=rule) + extra)
    return path


def run_cli(*args, check=True):
    r = subprocess.run([BINSYNTH, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError("binsynth {} failed ({}): {}".format(" ".join(map(str, args)), r.returncode, r.stderr))
    return r


def tree_bytes(root):
    root = pathlib.Path(root)
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file() and not p.name.startswith(".")}


def read_png(path):
    import png  # Debian's python3-png: an independent reader
    w, h, rows, info = png.Reader(filename=str(path)).read()
    a = np.vstack([np.asarray(r) for r in rows])
    planes = info.get("planes", 1)
    return a.reshape(h, w, planes) if planes > 1 else a.reshape(h, w)


@pytest.fixture(scope="session")
def tiny(tmp_path_factory):
    """The tiny config and the CLI's dataset of it (seed 11)."""
    d = tmp_path_factory.mktemp("tiny")
    cfg = write_config(d)
    run_cli("--seed", 11, "generate", cfg, "--out", d / "cli")
    return {"config": cfg, "cli": d / "cli", "dir": d}


def read_ply(path):
    """Vertices and triangles of an ASCII PLY (binsynth writes models/ in ASCII)."""
    lines = pathlib.Path(path).read_text().splitlines()
    end = lines.index("end_header")
    nv = int(next(l for l in lines if l.startswith("element vertex")).split()[-1])
    nf = int(next(l for l in lines if l.startswith("element face")).split()[-1])
    v = np.array([[float(x) for x in l.split()[:3]] for l in lines[end + 1:end + 1 + nv]])
    f = np.array([[int(x) for x in l.split()[1:4]] for l in lines[end + 1 + nv:end + 1 + nv + nf]])
    return v, f


def dataset_of(tmp_path_factory, name, text, *generate_args):
    """A config written from `text` (MODELS filled in) and the dataset generate makes of it."""
    d = tmp_path_factory.mktemp(name)
    cfg = d / (name + ".yaml")
    cfg.write_text(text.format(models=MODELS))
    run_cli(*generate_args, "generate", cfg, "--out", d / "out")
    return d, cfg


def load_json(path):
    with open(path) as f:
        return json.load(f)
