# The "naive" detector set of the reference study (docs/naive.md): 5-19 instances per image on
# random backgrounds, augmented. The study used 60,000 images per object on Pascal VOC photographs:
#   binsynth naive configs/naive_detector.yaml --out out/naive        # 200 images, about 15 s
# For the study's count set `images: 60000` (about 1.1 h on 2 cores at the measured 54,000
# images per hour, docs/aae.md) and set `backgrounds.folder` to a folder of photographs.
name: naive_plate
objects:
  - {name: plate, mesh: ../scenes/models/plate.ply, units: mm, obj_id: 1, color: [223, 214, 205]}
images: 200
images_per_chunk: 100           # one BOP scene folder per chunk (at most 1000)
camera: {resolution: [640, 480], intrinsics: {fx: 560, fy: 560, cx: 320, cy: 240}}   # the reference's K
instances: [5, 19]              # inclusive: the reference's np.random.randint(5, 20) (the study says 5-20)
distance_mm: [533, 800, 1067]   # triangular: the reference's radius 800 +- a third
position_fraction: 0.35
shading: {type: phong, ambient: 0.4, diffuse: 0.8, specular: 0.3, light_jitter: 0.1, color_jitter: 0.1}
backgrounds: {min_scale: 0.5}   # folder: VOCdevkit/VOC2012/JPEGImages (without one: procedural textures)
augment:                        # in this order, each with probability p
  - {type: crop, p: 0.5, range: [0, 0.1]}                   # per side; masks, boxes and K follow
  - {type: gaussian_blur, p: 0.3, range: [0, 1.2]}          # sigma (px)
  - {type: motion_blur, p: 0.1, range: [3, 9]}              # length (px)
  - {type: add, p: 0.5, range: [-25, 25], per_channel: 0.3}
  - {type: multiply, p: 0.5, range: [0.6, 1.4], per_channel: 0.5}
  - {type: contrast, p: 0.5, range: [0.5, 2.2], per_channel: 0.3}
  - {type: noise, p: 0.3, range: [0, 8], per_channel: 0.5}  # sigma (8-bit units)
  - {type: coarse_dropout, p: 0.3, range: [0, 0.1], size: 0.05}
  - {type: invert, p: 0.1, channel_p: 0.2}
output: {rgb_format: jpg, jpeg_quality: 95}
seed: 1
