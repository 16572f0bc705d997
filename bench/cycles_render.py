# Renders a scene exported by bench_vs_cycles (JSON) with Blender Cycles, for side-by-side
# benchmarks only (binsynth never depends on Blender).
#   blender -b --factory-startup -P cycles_render.py -- SCENE.json OUT.exr SPP [--index] [--seed S] [--window]
# Writes OUT.exr (linear RGBA float) and OUT.exr.json ({"seconds": scene sync + render + save}).
# --index: the object-index pass (instance index + 1, 0 = nothing) from one sample at the pixel
# centre (filter width ~0), in every channel. --window: only the scene's "window" pixels
# (border render, cropped).
import json
import math
import sys
import time

import bpy
from mathutils import Matrix, Vector

args = sys.argv[sys.argv.index("--") + 1:]
scene_file, out_file, spp = args[0], args[1], int(args[2])
index_pass = "--index" in args
use_window = "--window" in args
seed = int(args[args.index("--seed") + 1]) if "--seed" in args else 0
d = json.load(open(scene_file))
MM = 1e-3  # the export is in mm; Blender works in metres

bpy.ops.wm.read_factory_settings(use_empty=True)
sc = bpy.context.scene
sc.render.engine = "CYCLES"
cy = sc.cycles
cy.device = "CPU"
cy.samples = 1 if index_pass else spp
cy.use_adaptive_sampling = False
cy.use_denoising = False
r = d["render"]
cy.max_bounces = r["max_bounces"]
cy.diffuse_bounces = r["diffuse_bounces"]
cy.glossy_bounces = r["glossy_bounces"]
cy.transmission_bounces = 0
cy.volume_bounces = 0
cy.transparent_max_bounces = 0
cy.caustics_reflective = True
cy.caustics_refractive = False
cy.blur_glossy = 0.0  # no "filter glossy" bias: both renderers converge to their own unbiased image
cy.sample_clamp_direct = 0.0
cy.sample_clamp_indirect = 0.0
cy.pixel_filter_type = "BLACKMAN_HARRIS"
cy.filter_width = 0.01 if index_pass else r["filter_width"]
cy.seed = seed
sc.render.threads_mode = "FIXED"
sc.render.threads = int(r.get("threads", 2))
W, H = d["camera"]["width"], d["camera"]["height"]
sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = W, H, 100
sc.render.film_transparent = False
sc.view_settings.view_transform = "Standard"
sc.view_settings.look = "None"
sc.view_settings.exposure = 0.0
sc.view_settings.gamma = 1.0
if use_window:
    x0, y0, w, h = d["window"]
    # Border in [0, 1], y up. Blender 3.4 truncates border * size to pixels: a quarter pixel past
    # each edge lands on it whether it truncates or rounds.
    sc.render.use_border = True
    sc.render.use_crop_to_border = True
    sc.render.border_min_x, sc.render.border_max_x = (x0 + 0.25) / W, (x0 + w + 0.25) / W
    sc.render.border_min_y, sc.render.border_max_y = (H - y0 - h + 0.25) / H, (H - y0 + 0.25) / H
img = sc.render.image_settings
img.file_format = "OPEN_EXR"
img.color_depth = "32"
img.exr_codec = "ZIP"

# Camera: OpenCV K (pixel centres at integers) to Blender's lens, sensor and shift.
cam_d = bpy.data.cameras.new("cam")
k = d["camera"]
cam_d.sensor_fit = "HORIZONTAL" if W >= H else "VERTICAL"
cam_d.sensor_width = cam_d.sensor_height = 36.0
big = max(W, H)
cam_d.lens = (k["fx"] if W >= H else k["fy"]) * 36.0 / big
sc.render.pixel_aspect_x, sc.render.pixel_aspect_y = (1.0, k["fx"] / k["fy"]) if k["fx"] >= k["fy"] else (k["fy"] / k["fx"], 1.0)
cam_d.shift_x = -(k["cx"] - (W - 1) / 2) / big
cam_d.shift_y = (k["cy"] - (H - 1) / 2) / big
cam_d.clip_start, cam_d.clip_end = 1e-3, 100.0
cam = bpy.data.objects.new("cam", cam_d)
cam.rotation_mode = "QUATERNION"
m = Matrix([row[:] for row in k["world_from_cam"]])
m.translation = m.translation * MM
cam.matrix_world = m @ Matrix.Diagonal((1, -1, -1, 1))  # OpenCV (z forward, y down) -> Blender (-z forward, y up)
sc.collection.objects.link(cam)
sc.camera = cam

# Materials: the principled BSDF with the exported parameters; a base-colour texture (sRGB,
# bilinear, repeating, on the mesh's UV map "uv") and vertex colours (linear, attribute "col")
# multiply the base colour, as in binsynth.
mats = []
for md in d["materials"]:
    mat = bpy.data.materials.new(md["name"])
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    p = nodes["Principled BSDF"]
    p.inputs["Base Color"].default_value = (*md["base_color"], 1.0)
    factors = []
    if md.get("texture"):
        tex = nodes.new("ShaderNodeTexImage")
        tex.image = bpy.data.images.load(md["texture"], check_existing=True)
        tex.image.colorspace_settings.name = "sRGB"
        tex.interpolation, tex.extension = "Linear", "REPEAT"
        uv = nodes.new("ShaderNodeUVMap")
        uv.uv_map = "uv"
        links.new(uv.outputs["UV"], tex.inputs["Vector"])
        factors.append(tex.outputs["Color"])
    if md.get("vertex_colors"):
        vc = nodes.new("ShaderNodeVertexColor")
        vc.layer_name = "col"
        factors.append(vc.outputs["Color"])
    colour = None
    for f in factors:
        mix = nodes.new("ShaderNodeMixRGB")
        mix.blend_type = "MULTIPLY"
        mix.inputs["Fac"].default_value = 1.0
        if colour is None:
            mix.inputs["Color1"].default_value = (*md["base_color"], 1.0)
        else:
            links.new(colour, mix.inputs["Color1"])
        links.new(f, mix.inputs["Color2"])
        colour = mix.outputs["Color"]
    if colour is not None:
        links.new(colour, p.inputs["Base Color"])
    p.inputs["Metallic"].default_value = md["metallic"]
    p.inputs["Roughness"].default_value = md["roughness"]
    p.inputs["Specular"].default_value = md["blender_specular"]
    mats.append(mat)

# Meshes, one per model part, shared by all instances of the model.
meshes = []
for model in d["models"]:
    parts = []
    for part in model:
        me = bpy.data.meshes.new("m")
        v, t = part["positions"], part["triangles"]
        me.from_pydata([(v[i] * MM, v[i + 1] * MM, v[i + 2] * MM) for i in range(0, len(v), 3)], [],
                       [(t[i], t[i + 1], t[i + 2]) for i in range(0, len(t), 3)])
        me.polygons.foreach_set("use_smooth", [True] * len(me.polygons))
        if part.get("normals"):
            n = part["normals"]
            me.use_auto_smooth = True
            me.normals_split_custom_set_from_vertices([(n[i], n[i + 1], n[i + 2]) for i in range(0, len(n), 3)])
        if part.get("uvs"):  # per triangle corner: the loops in from_pydata's order
            me.uv_layers.new(name="uv").data.foreach_set("uv", part["uvs"])
        if part.get("colors"):  # per vertex, linear
            c = part["colors"]
            attr = me.color_attributes.new("col", "FLOAT_COLOR", "POINT")
            attr.data.foreach_set("color", [x for i in range(0, len(c), 3) for x in (c[i], c[i + 1], c[i + 2], 1.0)])
        me.materials.append(None)  # one slot, filled per object
        parts.append(me)
    meshes.append(parts)
for idx, inst in enumerate(d["instances"]):
    m = Matrix([row[:] for row in inst["world_from_model"]])
    m.translation = m.translation * MM
    for pi, me in enumerate(meshes[inst["model"]]):
        ob = bpy.data.objects.new(f"i{idx}_{pi}", me)
        ob.rotation_mode = "QUATERNION"  # matrix_world is stored decomposed: Euler angles lose precision near gimbal lock
        ob.matrix_world = m
        ob.pass_index = idx + 1
        sc.collection.objects.link(ob)
        ob.material_slots[0].link = "OBJECT"  # instances of one mesh may differ in material
        ob.material_slots[0].material = mats[inst["materials"][pi]]

# Lights, in binsynth's units: radiance for rect/sphere/environment, W/sr for point lights.
for li, l in enumerate(d["lights"]):
    col = l["color"]
    if l["type"] == "environment":
        world = bpy.data.worlds.new("world")
        world.use_nodes = True
        nt = world.node_tree
        bg = nt.nodes["Background"]
        bg.inputs["Strength"].default_value = l["intensity"]
        if l.get("map"):
            tex = nt.nodes.new("ShaderNodeTexEnvironment")
            tex.image = bpy.data.images.load(l["map"])
            tex.interpolation = "Closest"  # binsynth looks up texels without filtering
            coord = nt.nodes.new("ShaderNodeTexCoord")
            mapping = nt.nodes.new("ShaderNodeMapping")
            mapping.vector_type = "VECTOR"
            # binsynth: u = atan2(y, x) / 2pi; Blender: u = 0.5 - atan2(y, x) / 2pi. Mirroring x maps one onto the other.
            mapping.inputs["Scale"].default_value = (-1.0, 1.0, 1.0)
            nt.links.new(coord.outputs["Generated"], mapping.inputs["Vector"])
            nt.links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
            nt.links.new(tex.outputs["Color"], bg.inputs["Color"])
        else:
            bg.inputs["Color"].default_value = (*col, 1.0)
        sc.world = world
        continue
    ld = bpy.data.lights.new(f"l{li}", "AREA" if l["type"] == "rect" else "POINT")
    ld.color = col
    if l["type"] == "rect":
        sx, sy = l["size"][0] * MM, l["size"][1] * MM
        ld.shape = "RECTANGLE"
        ld.size, ld.size_y = sx, sy
        # Blender 3.4's area lamp of power P emits radiance P / (4 A), not the Lambertian P / (pi A):
        # measured by bench_vs_cycles' radiometry check (with pi L A its rect lights were 4/pi too dim).
        ld.energy = l["intensity"] * 4 * sx * sy
        z = -Vector(l["direction"])
        x = Vector(l["u_axis"])
        y = z.cross(x)
        rot = Matrix((x, y, z)).transposed()
    elif l["type"] == "sphere":
        rad = l["radius"] * MM
        ld.shadow_soft_size = rad
        ld.energy = l["intensity"] * 4 * math.pi * math.pi * rad * rad  # P = L pi (4 pi r^2)
        rot = Matrix.Identity(3)
    else:  # point
        ld.shadow_soft_size = 0.0
        ld.energy = l["intensity"] * 4 * math.pi
        rot = Matrix.Identity(3)
    ob = bpy.data.objects.new(f"l{li}", ld)
    ob.rotation_mode = "QUATERNION"
    mw = rot.to_4x4()
    mw.translation = Vector(l["position"]) * MM
    ob.matrix_world = mw
    sc.collection.objects.link(ob)

if index_pass:
    bpy.context.view_layer.use_pass_object_index = True
    sc.use_nodes = True
    nt = sc.node_tree
    rl, comp = nt.nodes["Render Layers"], nt.nodes["Composite"]
    nt.links.new(rl.outputs["IndexOB"], comp.inputs["Image"])
sc.render.filepath = out_file
t0 = time.time()
bpy.ops.render.render(write_still=True)
seconds = time.time() - t0
json.dump({"seconds": seconds, "spp": cy.samples, "blender": bpy.app.version_string}, open(out_file + ".json", "w"))
