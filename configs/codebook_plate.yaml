# Balanced icosphere codebook of the sample plate at ~5 degrees covering radius (75144 crops).
# binsynth codebook configs/codebook_plate.yaml --out out/codebook_plate
model: {mesh: ../scenes/models/plate.ply, units: mm}
grid: {type: icosphere, spacing_deg: 5}
render:
  resolution: [720, 540]
  intrinsics: {fx: 1075.65, fy: 1073.90, cx: 360, cy: 270}
  distance_mm: 700
  crop_size: 128
  pad_factor: 1.2
  shading: phong
