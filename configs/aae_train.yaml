# AAE training pairs with the reference settings (docs/aae.md): the reference's 20,000 pairs per
# object (NOOF_TRAINING_IMGS), about 16 s on 2 cores (73,000 pairs per minute, Phong, measured):
#   binsynth aae-train configs/aae_train.yaml --out out/aae_plate
#   binsynth aae-train configs/aae_train.yaml --models out/dataset/models --out out/aae   # one per obj_id
model: {mesh: ../scenes/models/plate.ply, units: mm}
# occluder_models: [{mesh: ../scenes/models/pegs.ply}]   # other parts for multi-object crops
render:                      # the codebook's render block (docs/codebook.md): same crops as the codebook
  resolution: [720, 540]
  intrinsics: {fx: 1075.65, fy: 1073.90, cx: 360, cy: 270}
  distance_mm: 700
  crop_size: 128
  pad_factor: 1.2
  crop_border: clip          # AAE's extract_square_patch: cut to the image, stretched (or pad)
  pixel_center: opengl       # AAE's renders sample pixel centres at x + 0.5 (or integer: BOP's)
  aae_model: reconst         # AAE's MODEL: reconst (vertex colours, 160 grey without) or cad
  shading: phong             # or path (with material, path_tracer: {spp: 16})
  depth: false               # true: depth_x and depth_y (float32 mm) in the .npz too
train:
  count: 20000               # AAE's NOOF_TRAINING_IMGS
  max_rel_offset: 0.2        # AAE's MAX_REL_OFFSET
  light_box_cam: [[0, 0, -1000], [1000, 1000, 0]]    # AAE's 1000 U[0,1]^3 in its eye space = OpenCV's (x, y, -z)
  ambient_jitter: 0
  diffuse_jitter: 0.1
  specular_jitter: 0.1
  occluders: 0               # or {count: 2, lateral: 1.0, mask: target}
  chunk_size: 1000
seed: 1
