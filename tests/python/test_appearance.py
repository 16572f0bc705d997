# Parts as their files describe them (issue: model appearance): vertex colours (furnace-style
# check and in a dataset through parts_from), UV orientation per format (PLY, OBJ + MTL, glTF)
# against an independent projection, and the models/ folder keeping colours and textures.
import base64
import json
import os
import struct

os.environ.setdefault("OPENCV_IO_ENABLE_OPENEXR", "1")
import cv2  # noqa: E402
import numpy as np  # noqa: E402
import png  # noqa: E402
import pytest  # noqa: E402

import binsynth  # noqa: E402
from conftest import run_cli  # noqa: E402


def srgb_to_linear(c):
    c = np.asarray(c, float)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def banded_sphere_ply(path, radius=10.0, bands_deg=20, colours=((200, 40, 30), (40, 180, 60)), segments=48, rings=36):
    """A UV sphere whose latitude bands alternate between two vertex colours (faces split per band)."""
    verts, faces = [], []
    for r in range(rings):
        lat0, lat1 = -90 + 180 * r / rings, -90 + 180 * (r + 1) / rings
        col = colours[int(np.floor((0.5 * (lat0 + lat1) + 90) / bands_deg)) % 2]
        base = len(verts)
        for lat in (lat0, lat1):
            for s in range(segments + 1):
                lon = 2 * np.pi * s / segments
                p = radius * np.array([np.cos(np.radians(lat)) * np.cos(lon), np.cos(np.radians(lat)) * np.sin(lon), np.sin(np.radians(lat))])
                verts.append((*p, *(p / radius), *col))
        for s in range(segments):
            a, b, c, d = base + s, base + s + 1, base + segments + 1 + s + 1, base + segments + 1 + s
            if r > 0:
                faces.append((a, b, c))
            if r < rings - 1:
                faces.append((a, c, d))
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % len(verts))
        f.write("".join("property float %s\n" % k for k in ("x", "y", "z", "nx", "ny", "nz")))
        f.write("property uchar red\nproperty uchar green\nproperty uchar blue\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(faces))
        for v in verts:
            f.write("%.6f %.6f %.6f %.6f %.6f %.6f %d %d %d\n" % v)
        for t in faces:
            f.write("3 %d %d %d\n" % t)
    return colours


def lambert_preset(folder):
    (folder / "materials").mkdir(exist_ok=True)
    (folder / "materials" / "lambert.yaml").write_text("base_color: [0.5, 0.5, 0.5]\nroughness: 1.0\nmetallic: 0.0\nspecular: 0.0\n")


def test_vertex_colours_under_a_white_environment_are_the_albedo(tmp_path):
    colours = banded_sphere_ply(tmp_path / "sphere.ply")
    lambert_preset(tmp_path)
    (tmp_path / "scene.yaml").write_text("""\
camera:
  resolution: [96, 96]
  intrinsics: {fx: 300, fy: 300, cx: 47.5, cy: 47.5}
  pose: {cam_R_w2c: [1, 0, 0, 0, 0, -1, 0, 1, 0], cam_t_w2c: [0, 0, 120]}
objects:
  - {name: sphere, mesh: sphere.ply, units: mm, material: lambert, obj_id: 1}
lights:
  - {type: environment, color: [1, 1, 1], intensity: 1}
render: {spp: 256, max_bounces: 4}
""")
    run_cli("render", tmp_path / "scene.yaml", "--out", tmp_path / "out")
    rgb = cv2.imread(str(tmp_path / "out" / "rgb.exr"), cv2.IMREAD_UNCHANGED)[:, :, ::-1]
    depth = cv2.imread(str(tmp_path / "out" / "depth.exr"), cv2.IMREAD_UNCHANGED)
    normals = cv2.imread(str(tmp_path / "out" / "normals.exr"), cv2.IMREAD_UNCHANGED)[:, :, ::-1]
    # A convex Lambertian surface under a constant unit sky reflects its albedo (furnace test):
    # away from the silhouette, each pixel is the linear value of one of the two vertex colours.
    inner = (depth > 0) & (np.abs(normals[:, :, 2]) > 0.5)
    inner &= cv2.erode(inner.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    albedo = srgb_to_linear(np.array(colours) / 255.0)
    d = np.stack([np.abs(rgb[inner] - a).max(axis=1) for a in albedo])
    nearest = d.min(axis=0)
    assert np.median(nearest) < 0.02  # band edges blur within a pixel
    assert np.mean(nearest < 0.04) > 0.85
    share = np.bincount(d.argmin(axis=0), minlength=2) / inner.sum()
    assert share.min() > 0.2  # both colours are there


def bop_models_folder(folder):
    folder.mkdir(parents=True)
    colours = banded_sphere_ply(folder / "obj_000001.ply")
    (folder / "models_info.json").write_text(json.dumps({"1": {"diameter": 20.0}}))
    return colours


def test_parts_from_renders_the_vertex_colours_of_every_visible_instance(tmp_path):
    colours = bop_models_folder(tmp_path / "models")
    (tmp_path / "cfg.yaml").write_text("""\
seed: 2
scenes: 1
views: 1
parts_from: {bop_models: models}
count: 12
bin: {inner_size: [90, 70, 50], wall: 5, material: grey_bin}
camera: {resolution: [320, 240], intrinsics: {fx: 500, fy: 500, cx: 159.5, cy: 119.5}, height_mm: [250, 250], cap_angle_deg: 0}
lights: {count: [2, 2], environment: [0.3, 0.3]}
materials: {albedo_jitter: 0, roughness_jitter: 0}
render: {spp: 16, max_bounces: 3}
output: {rgb_format: png}
""")
    view = binsynth.Generator(str(tmp_path / "cfg.yaml"), seed=2).scene(0).views[0]
    rgb = view.rgb.astype(float)
    checked = 0
    for g, info in enumerate(view.gt):
        mask = view.masks_visib[g]
        if info["px_count_visib"] < 300:
            continue
        px = rgb[mask]
        redder = (px[:, 0] > 1.4 * px[:, 1]).mean()
        greener = (px[:, 1] > 1.4 * px[:, 0]).mean()
        assert redder > 0.1 and greener > 0.1, (g, redder, greener)
        checked += 1
    assert checked >= 3
    # The dataset's models/ keeps the colours (BOP's PLY layout: uchar red, green, blue).
    binsynth.generate(str(tmp_path / "cfg.yaml"), tmp_path / "ds", seed=2)
    text = (tmp_path / "ds" / "models" / "obj_000001.ply").read_text()
    assert "property uchar red" in text
    rows = [line.split() for line in text.split("end_header\n")[1].splitlines() if len(line.split()) == 9]
    seen = {tuple(int(v) for v in r[6:9]) for r in rows}
    assert seen == set(colours)
    # file_colors: ignore renders the preset instead.
    cfg = binsynth.load_config(tmp_path / "cfg.yaml")
    cfg["parts_from"]["file_colors"] = "ignore"
    grey = binsynth.Generator(cfg, seed=2).scene(0).views[0]
    px = grey.rgb[grey.instance_ids >= 0].astype(float)
    assert np.mean(np.abs(px[:, 0] - px[:, 1]) < 12) > 0.9


# --- UV orientation: a 40 x 40 mm quad textured with a marker at a known (u, v) -------------

MARK_UV = (0.8, 0.25)  # right of centre, low in v (v up: towards the quad's -y edge)


def marker_texture(path, size=64):
    img = np.full((size, size, 3), 230, np.uint8)
    # Image row 0 is the top of the texture (v = 1 in the PLY/OBJ convention).
    cx, cy = int(MARK_UV[0] * size), int((1 - MARK_UV[1]) * size)
    img[cy - 4:cy + 4, cx - 4:cx + 4] = (20, 20, 200)
    png.from_array(img.reshape(size, size * 3), "RGB").save(str(path))


QUAD = [(-20, -20, 0), (20, -20, 0), (20, 20, 0), (-20, 20, 0)]
QUAD_UV = [(0, 0), (1, 0), (1, 1), (0, 1)]  # OBJ/PLY convention: v up


def write_ply(folder):
    marker_texture(folder / "tex.png")
    rows = "".join("%g %g %g %g %g\n" % (*p, *uv) for p, uv in zip(QUAD, QUAD_UV))
    (folder / "quad.ply").write_text("ply\nformat ascii 1.0\ncomment TextureFile tex.png\nelement vertex 4\nproperty float x\nproperty float y\n"
                                     "property float z\nproperty float texture_u\nproperty float texture_v\nelement face 2\n"
                                     "property list uchar int vertex_indices\nend_header\n" + rows + "3 0 1 2\n3 0 2 3\n")
    return "quad.ply"


def write_obj(folder):
    marker_texture(folder / "tex.png")
    (folder / "quad.mtl").write_text("newmtl m\nKd 1 1 1\nmap_Kd tex.png\n")
    lines = ["mtllib quad.mtl", "usemtl m"] + ["v %g %g %g" % p for p in QUAD] + ["vt %g %g" % uv for uv in QUAD_UV]
    lines += ["vn 0 0 1"] * 0 + ["f 1/1 2/2 3/3", "f 1/1 3/3 4/4"]
    (folder / "quad.obj").write_text("\n".join(lines) + "\n")
    return "quad.obj"


def write_gltf(folder):
    marker_texture(folder / "tex.png")
    pos = np.array(QUAD, np.float32) / 1000.0  # glTF is in metres
    uv = np.array([(u, 1 - v) for u, v in QUAD_UV], np.float32)  # glTF: v down from the image's top
    idx = np.array([0, 1, 2, 0, 2, 3], np.uint16)
    blob = pos.tobytes() + uv.tobytes() + idx.tobytes()
    doc = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0, "roughnessFactor": 1}}],
        "textures": [{"source": 0}], "images": [{"uri": "tex.png"}],
        "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                        {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-0.02, -0.02, 0], "max": [0.02, 0.02, 0]},
                      {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                      {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],
    }
    (folder / "quad.gltf").write_text(json.dumps(doc))
    return "quad.gltf"


def overhead_scene(path, mesh, units, size, f, distance, lights, render):
    """A scene file: one object under a camera looking straight down from `distance` mm."""
    w, h = size
    path.write_text(f"""\
camera:
  resolution: [{w}, {h}]
  intrinsics: {{fx: {f}, fy: {f}, cx: {(w - 1) / 2}, cy: {(h - 1) / 2}}}
  pose: {{cam_R_w2c: [1, 0, 0, 0, -1, 0, 0, 0, -1], cam_t_w2c: [0, 0, {distance}]}}
objects:
  - {{name: quad, mesh: {mesh}, units: {units}, material: lambert, obj_id: 1}}
lights:
{lights}
render: {render}
""")


@pytest.mark.parametrize("writer", [write_ply, write_obj, write_gltf], ids=["ply", "obj_mtl", "gltf"])
def test_a_texture_marker_lands_where_its_uv_projects(tmp_path, writer):
    mesh = writer(tmp_path)
    units = "m" if mesh.endswith(".gltf") else "mm"
    lambert_preset(tmp_path)
    overhead_scene(tmp_path / "scene.yaml", mesh, units, (160, 120), 250, 150, "  - {type: environment, color: [1, 1, 1], intensity: 1}",
                   "{spp: 16, max_bounces: 1}")
    run_cli("render", tmp_path / "scene.yaml", "--out", tmp_path / "out")
    rgb = cv2.imread(str(tmp_path / "out" / "rgb.png"))  # BGR
    marker = (rgb[:, :, 0].astype(int) - rgb[:, :, 2] > 60)  # the blue square (BGR: blue high, red low)
    assert marker.sum() > 10, mesh
    ys, xs = np.nonzero(marker)
    # Independently: the surface point of (u, v) on the quad (bilinear in the corners), then the
    # pinhole projection with the scene's camera (world -> camera: x, -y, -z + 150).
    u, v = MARK_UV
    p = np.array([-20 + 40 * u, -20 + 40 * v, 0.0])
    cam = np.array([p[0], -p[1], 150 - p[2]])
    expect = (250 * cam[0] / cam[2] + 79.5, 250 * cam[1] / cam[2] + 59.5)
    assert abs(xs.mean() - expect[0]) < 1.5 and abs(ys.mean() - expect[1]) < 1.5, (mesh, xs.mean(), ys.mean(), expect)


def test_the_three_formats_render_the_same_quad(tmp_path):
    images = []
    for writer in (write_ply, write_obj, write_gltf):
        d = tmp_path / writer.__name__
        d.mkdir()
        test_a_texture_marker_lands_where_its_uv_projects(d, writer)
        images.append(cv2.imread(str(d / "out" / "rgb.png")).astype(int))
    assert np.mean(np.abs(images[0] - images[1])) < 1.0 and np.mean(np.abs(images[0] - images[2])) < 1.0


def test_bad_appearance_input_is_refused_with_the_file(tmp_path):
    write_ply(tmp_path)
    (tmp_path / "tex.png").write_bytes(b"\x89PNG\r\n\x1a\n broken")
    lambert_preset(tmp_path)
    (tmp_path / "scene.yaml").write_text("""\
camera: {resolution: [32, 24], intrinsics: {fx: 50, fy: 50, cx: 15.5, cy: 11.5}, pose: {cam_R_w2c: [1, 0, 0, 0, -1, 0, 0, 0, -1], cam_t_w2c: [0, 0, 150]}}
objects:
  - {name: quad, mesh: quad.ply, units: mm, material: lambert}
lights: [{type: environment, color: [1, 1, 1], intensity: 1}]
""")
    r = run_cli("render", tmp_path / "scene.yaml", "--out", tmp_path / "out", check=False)
    assert r.returncode == 2 and "scene.yaml:3:" in r.stderr and "tex.png" in r.stderr and len(r.stderr.splitlines()) == 1, r.stderr
    assert not (tmp_path / "out").exists()
    (tmp_path / "tex.png").unlink()
    r = run_cli("render", tmp_path / "scene.yaml", "--out", tmp_path / "out", check=False)
    assert r.returncode == 2 and "tex.png" in r.stderr, r.stderr
    # NaN vertex colours
    (tmp_path / "nan.ply").write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                      "property float red\nproperty float green\nproperty float blue\nelement face 1\n"
                                      "property list uchar int vertex_indices\nend_header\n0 0 0 nan 0 0\n10 0 0 0 0 0\n0 10 0 0 0 0\n3 0 1 2\n")
    (tmp_path / "scene.yaml").write_text((tmp_path / "scene.yaml").read_text().replace("quad.ply", "nan.ply"))
    r = run_cli("render", tmp_path / "scene.yaml", "--out", tmp_path / "out", check=False)
    assert r.returncode == 2 and "colour" in r.stderr, r.stderr


def textured_cube_ply(folder, half=8.0):
    marker_texture(folder / "tex.png")
    verts, faces = [], []
    for axis in range(3):
        for sign in (-1, 1):
            base = len(verts)
            for (a, b) in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = [0.0, 0.0, 0.0]
                p[axis] = sign * half
                p[(axis + 1) % 3] = a * half
                p[(axis + 2) % 3] = b * half
                verts.append((*p, (a + 1) / 2, (b + 1) / 2))
            faces += [(base, base + 1, base + 2), (base, base + 2, base + 3)] if sign > 0 else [(base, base + 2, base + 1), (base, base + 3, base + 2)]
    with open(folder / "cube.ply", "w") as f:
        f.write("ply\nformat ascii 1.0\ncomment TextureFile tex.png\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
                "property float texture_u\nproperty float texture_v\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n" % (len(verts), len(faces)))
        f.writelines("%g %g %g %g %g\n" % v for v in verts)
        f.writelines("3 %d %d %d\n" % t for t in faces)


def test_models_folder_keeps_the_texture_and_validate_reads_it(tmp_path):
    textured_cube_ply(tmp_path)
    (tmp_path / "cfg.yaml").write_text("""\
scenes: 1
views: 1
part: {mesh: cube.ply, units: mm, material: grey_abs, obj_id: 3}
count: 5
bin: {inner_size: [80, 60, 40], wall: 5}
camera: {resolution: [160, 120], intrinsics: {fx: 250, fy: 250, cx: 79.5, cy: 59.5}, height_mm: [250, 250], cap_angle_deg: 0}
render: {spp: 4}
""")
    run_cli("generate", tmp_path / "cfg.yaml", "--out", tmp_path / "ds")
    models = tmp_path / "ds" / "models"
    assert (models / "obj_000003.png").read_bytes() == (tmp_path / "tex.png").read_bytes()
    text = (models / "obj_000003.ply").read_text()
    assert "comment TextureFile obj_000003.png" in text and "property float texture_u" in text
    r = run_cli("validate", tmp_path / "ds", check=False)
    assert r.returncode == 0, r.stdout + r.stderr


@pytest.mark.parametrize("shading", ["phong", "path"])
def test_aae_crops_of_a_vertex_coloured_model_carry_its_colours(tmp_path, shading):
    banded_sphere_ply(tmp_path / "sphere.ply")
    (tmp_path / "aae.yaml").write_text(f"""\
model: {{mesh: sphere.ply, units: mm}}
render: {{resolution: [320, 240], intrinsics: {{fx: 500, fy: 500, cx: 160, cy: 120}}, distance_mm: 150, crop_size: 64, shading: {shading},
          path_tracer: {{spp: 4}}}}
train: {{count: 12, chunk_size: 12}}
seed: 1
""".replace(", path_tracer: {spp: 4}" if shading == "phong" else "@@", ""))
    run_cli("aae-train", tmp_path / "aae.yaml", "--out", tmp_path / "out")
    data = np.load(tmp_path / "out" / "train.npz")
    for key in ("train_x", "train_y"):
        crops = data[key].astype(float)  # N x S x S x 3, BGR as the reference's cv2 images
        assert crops.shape[0] == 12
        for c in crops:
            b, g, r = c[..., 0], c[..., 1], c[..., 2]
            lit = c.max(axis=2) > 30
            assert (r[lit] > 1.4 * g[lit]).mean() > 0.1 and (g[lit] > 1.4 * r[lit]).mean() > 0.1, key


# --- PBR texture sets (ambientCG layout) and environment-map folders -----------------------

def make_texture_sets(root, dx=False):
    """Two small sets: an orange/white checker (roughness and a bumpy normal map) and striped planks."""
    n = 64
    y, x = np.mgrid[0:n, 0:n]
    chk = ((x // 8 + y // 8) % 2).astype(bool)
    d = root / "sets" / "Checker"
    d.mkdir(parents=True)
    cv2.imwrite(str(d / "Checker_Color.png"), np.where(chk[..., None], [40, 120, 230], [235, 235, 235]).astype(np.uint8))
    cv2.imwrite(str(d / "Checker_Roughness.png"), np.where(chk, 60, 200).astype(np.uint8))
    nx = -0.5 * np.cos(x / n * 2 * np.pi * 4)
    ny = 0.4 * np.sin(y / n * 2 * np.pi * 3)
    nz = np.sqrt(1 - nx ** 2 - ny ** 2)
    green = -ny if dx else ny  # DirectX maps store -y
    cv2.imwrite(str(d / ("Checker_NormalDX.png" if dx else "Checker_NormalGL.png")),
                (np.stack([nz, green, nx], -1) * 127.5 + 127.5).round().astype(np.uint8))
    d = root / "sets" / "Planks"
    d.mkdir(parents=True)
    s = np.sin(y / 3.0)
    cv2.imwrite(str(d / "Planks_Color.jpg"), np.stack([30 + 20 * s, 80 + 30 * s, 140 + 40 * s], -1).clip(0, 255).astype(np.uint8))
    cv2.imwrite(str(d / "Planks_Displacement.png"), np.zeros((n, n), np.uint8))  # ignored
    (root / "sets" / "notes").mkdir()  # a folder without a set is skipped
    h = root / "hdri"
    h.mkdir()
    for i, (sky, ground) in enumerate([((1.0, 0.9, 0.8), (0.2, 0.2, 0.2)), ((0.5, 0.7, 1.0), (0.3, 0.25, 0.2))]):
        img = np.zeros((32, 64, 3), np.float32)
        img[:16], img[16:] = sky[::-1], ground[::-1]
        img[4:8, 10:14] = 30
        cv2.imwrite(str(h / ("sky%d.hdr" % i)), img)


SETS_CFG = """\
seed: 4
scenes: 2
views: 1
part: {mesh: %s, units: mm, material: grey_abs}
count: 12
bin: {inner_size: [160, 120, 60], wall: 6, material: blue_bin}
bin_appearance: {textures: sets, tile_mm: [60, 120]}
floor: {textures: sets, tile_mm: [100, 200]}
distractors: {count: [2, 3], textures: sets}
materials: {textures: sets, share: 0.5, tile_mm: [20, 40]}
lights: {count: [1, 2], environment: [0.5, 1.0], environment_maps: hdri}
camera: {resolution: [200, 150], intrinsics: {fx: 190, fy: 190, cx: 99.5, cy: 74.5}, height_mm: [300, 300], cap_angle_deg: 0}
render: {spp: 4, max_bounces: 2}
output: {rgb_format: png}
"""


def test_texture_sets_dress_bin_floor_distractors_and_parts_deterministically(tmp_path):
    from conftest import MODELS, tree_bytes
    make_texture_sets(tmp_path)
    (tmp_path / "cfg.yaml").write_text(SETS_CFG % (MODELS / "plate.ply"))
    run_cli("--threads", 1, "generate", tmp_path / "cfg.yaml", "--out", tmp_path / "a")
    run_cli("--threads", 2, "generate", tmp_path / "cfg.yaml", "--out", tmp_path / "b")
    assert tree_bytes(tmp_path / "a") == tree_bytes(tmp_path / "b")
    view = binsynth.Generator(str(tmp_path / "cfg.yaml")).scene(0).views[0]
    rgb = view.rgb.astype(int)
    assert np.array_equal(rgb, read_png_rgb(tmp_path / "a" / "train_pbr" / "000000" / "rgb" / "000000.png"))
    background = view.instance_ids < 0  # bin and floor
    px = rgb[background]
    orange = (px[:, 0] > px[:, 2] + 60).mean()
    light = (px.min(axis=1) > 150).mean()
    assert orange > 0.05 and light > 0.05, (orange, light)  # the checker (or planks) cover the background, not one flat colour
    # An edited config without the sets renders the preset again (a flat blue bin).
    cfg = binsynth.load_config(tmp_path / "cfg.yaml")
    for key in ("bin_appearance", "floor", "distractors", "materials"):
        del cfg[key]
    cfg["lights"] = {"count": [1, 2], "environment": [0.5, 1.0]}
    plain = binsynth.Generator(cfg).scene(0).views[0].rgb.astype(int)
    assert (plain[:, :, 2] > plain[:, :, 0] + 20).mean() > 0.3  # blue dominates


def read_png_rgb(path):
    return cv2.imread(str(path))[:, :, ::-1].astype(int)


def test_directx_and_opengl_normal_maps_render_alike(tmp_path):
    from conftest import MODELS
    images = []
    for name, dx, stored_as_dx in (("gl", False, False), ("dx", True, True), ("dx_unflipped", True, False)):
        d = tmp_path / name
        d.mkdir()
        make_texture_sets(d, dx=stored_as_dx)
        if dx and not stored_as_dx:  # a GL map under a DX name: what a missing flip would render
            nd = d / "sets" / "Checker"
            (nd / "Checker_NormalGL.png").rename(nd / "Checker_NormalDX.png")
        (d / "cfg.yaml").write_text(SETS_CFG % (MODELS / "plate.ply"))
        images.append(binsynth.Generator(str(d / "cfg.yaml")).scene(0).views[0].rgb.astype(float))
    # Same surfaces (the DX map's green is the GL map's negated, to 8-bit rounding): only the
    # path tracer's noise differs, where a slightly different normal changes a sample.
    same = np.mean(np.abs(images[0] - images[1]))
    flipped = np.mean(np.abs(images[0] - images[2]))
    assert same < 0.5 and flipped > 4 * same, (same, flipped)


def test_bad_texture_folders_are_refused_at_their_key(tmp_path):
    from conftest import MODELS
    make_texture_sets(tmp_path)
    base = SETS_CFG % (MODELS / "plate.ply")
    (tmp_path / "empty").mkdir()
    cases = [
        (base.replace("bin_appearance: {textures: sets", "bin_appearance: {textures: empty"), "bin_appearance.textures", "holds no texture set"),
        (base.replace("environment_maps: hdri", "environment_maps: empty"), "lights.environment_maps", "holds no environment maps"),
        (base.replace("materials: {textures: sets, share: 0.5", "materials: {textures: sets, share: 1.5"), "materials.share", ""),
        (base.replace("distractors: {count: [2, 3], textures: sets}", "distractors: {count: [2, 3], textures: nowhere}"), "distractors.textures", "not a folder"),
    ]
    for i, (text, field, what) in enumerate(cases):
        p = tmp_path / ("bad%d.yaml" % i)
        p.write_text(text)
        r = run_cli("generate", p, "--out", tmp_path / ("out%d" % i), check=False)
        assert r.returncode == 2 and field in r.stderr and what in r.stderr and len(r.stderr.splitlines()) == 1, r.stderr
        assert not (tmp_path / ("out%d" % i)).exists()
    bad_sky = np.ones((16, 32, 3), np.float32)
    bad_sky[3, 5] = np.nan
    (tmp_path / "nan_hdri").mkdir()
    cv2.imwrite(str(tmp_path / "nan_hdri" / "sky.exr"), bad_sky)
    p = tmp_path / "nan_sky.yaml"
    p.write_text(base.replace("environment_maps: hdri", "environment_maps: nan_hdri"))
    r = run_cli("generate", p, "--out", tmp_path / "out_nan", check=False)
    assert r.returncode == 2 and "lights.environment_maps" in r.stderr and "non-finite" in r.stderr, r.stderr
    assert not (tmp_path / "out_nan").exists()
    (tmp_path / "sets" / "Planks" / "Planks_Color.jpg").write_bytes(b"\xff\xd8\xff broken")
    p = tmp_path / "broken.yaml"
    p.write_text(base)
    r = run_cli("generate", p, "--out", tmp_path / "outb", check=False)
    assert r.returncode == 2 and "Planks_Color.jpg" in r.stderr and "broken.yaml:" in r.stderr, r.stderr


def test_the_denoiser_keeps_a_checker_texture(tmp_path):
    """A checker-textured quad under a small light: the denoiser keeps the checker's contrast and
    beats its own 16 raw samples against a 4096-spp reference."""
    n = 64
    y, x = np.mgrid[0:n, 0:n]
    chk = ((x // 4 + y // 4) % 2).astype(bool)  # 4-texel squares: high frequency on screen
    write_ply(tmp_path)
    cv2.imwrite(str(tmp_path / "tex.png"), np.where(chk[..., None], 230, 25).astype(np.uint8).repeat(3, axis=2))  # the checker instead
    lambert_preset(tmp_path)

    def render(spp, denoise):
        out = tmp_path / ("r%d%s" % (spp, "d" if denoise else ""))
        overhead_scene(tmp_path / "s.yaml", "quad.ply", "mm", (96, 96), 200, 120,
                       "  - {type: sphere, position: [30, 20, 80], radius: 8, intensity: 3}\n  - {type: environment, color: [1, 1, 1], intensity: 0.1}",
                       "{spp: %d, max_bounces: 2, denoise: %s}" % (spp, str(denoise).lower()))
        run_cli("render", tmp_path / "s.yaml", "--out", out)
        linear = cv2.imread(str(out / "rgb.exr"), cv2.IMREAD_UNCHANGED).astype(float)
        return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * np.maximum(linear, 0) ** (1 / 2.4) - 0.055).clip(0, 1)  # sRGB, unquantised

    ref, raw, den, raw16 = render(4096, False), render(128, False), render(16, True), render(16, False)
    psnr = lambda a: 10 * np.log10(1.0 / np.mean((a - ref) ** 2))
    # On this nearly noise-free quad (one small light, a dim sky) raw 128 spp is close to exact and
    # the filter's small bias on pixels straddling texel edges counts; the textured-pile criterion
    # (denoised 16 spp against raw 128) is measured by bench_vs_cycles' textured scene
    # (docs/rendering.md). Here it must beat its own 16 samples.
    assert psnr(den) > psnr(raw16), (psnr(den), psnr(raw16), psnr(raw))
    # Edge contrast: mean of the light squares minus the dark ones, on the reference's own split.
    grey = ref.mean(axis=2)
    light, dark = grey > np.percentile(grey, 60), grey < np.percentile(grey, 40)
    contrast = lambda a: a.mean(axis=2)[light].mean() - a.mean(axis=2)[dark].mean()
    assert contrast(den) > 0.95 * contrast(ref), (contrast(den), contrast(ref))


@pytest.mark.parametrize("shading", ["phong", "path"])
def test_naive_set_of_a_vertex_coloured_model_carries_its_colours(tmp_path, shading):
    banded_sphere_ply(tmp_path / "sphere.ply")
    extra = ", path_tracer: {spp: 4, max_bounces: 1}" if shading == "path" else ""
    (tmp_path / "naive.yaml").write_text(f"""\
name: naive_sphere
objects: [{{name: sphere, mesh: sphere.ply, units: mm, obj_id: 1}}]
images: 4
images_per_chunk: 4
camera: {{resolution: [256, 192], intrinsics: {{fx: 300, fy: 300, cx: 128, cy: 96}}}}
position_fraction: 0.6
instances: [3, 4]
distance_mm: [150, 200, 250]
shading: {{type: {shading}, ambient: 0.5, diffuse: 0.8, specular: 0.1{extra}}}
augment: []
output: {{rgb_format: png}}
seed: 4
""")
    run_cli("naive", tmp_path / "naive.yaml", "--out", tmp_path / "out")
    chunk = tmp_path / "out" / "train_naive" / "000000"
    gts = json.load(open(chunk / "scene_gt.json"))
    both = 0
    for im, entries in gts.items():
        rgb = cv2.imread(str(chunk / "rgb" / f"{int(im):06d}.png"))[..., ::-1].astype(float)
        for g in range(len(entries)):
            m = cv2.imread(str(chunk / "mask_visib" / f"{int(im):06d}_{g:06d}.png"), cv2.IMREAD_GRAYSCALE) > 0
            if m.sum() < 200:
                continue
            r, gg = rgb[..., 0][m], rgb[..., 1][m]
            both += (r > 1.4 * gg).mean() > 0.1 and (gg > 1.4 * r).mean() > 0.1
    assert both >= 4
    # The models/ folder keeps the colours, and file_colors: ignore renders the one colour.
    assert "property uchar red" in (tmp_path / "out" / "models" / "obj_000001.ply").read_text()
    (tmp_path / "ignore.yaml").write_text((tmp_path / "naive.yaml").read_text().replace("obj_id: 1}", "obj_id: 1, file_colors: ignore}"))
    run_cli("naive", tmp_path / "ignore.yaml", "--out", tmp_path / "ign")
    rgb = cv2.imread(str(tmp_path / "ign" / "train_naive" / "000000" / "rgb" / "000000.png"))[..., ::-1].astype(float)
    m = cv2.imread(str(tmp_path / "ign" / "train_naive" / "000000" / "mask_visib" / "000000_000000.png"), cv2.IMREAD_GRAYSCALE) > 0
    assert (rgb[..., 0][m] > 1.4 * rgb[..., 1][m]).mean() < 0.01
