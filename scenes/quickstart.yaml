# A few boxes in a blue bin, seen from 30 cm above. Lengths are mm, world z is up.
camera:
  resolution: [640, 480]
  intrinsics: {fx: 610.0, fy: 610.0, cx: 319.5, cy: 239.5}
  pose:
    look_at: {eye: [0, -60, 300], target: [0, 0, 0], up: [0, 1, 0]}
objects:
  - name: bin
    primitive: {type: bin, inner_size: [300, 220, 80], wall: 6}
    material: blue_bin
  - name: floor
    primitive: {type: plane, size: [2000, 2000]}
    material: matte_floor
    pose: {t: [0, 0, -6]}
  - name: part_a
    primitive: {type: box, size: [36, 23, 8]}
    material: grey_abs
    obj_id: 1
    pose: {t: [-20, 10, 4], euler_xyz_deg: [0, 0, 25]}
  - name: part_b
    primitive: {type: box, size: [36, 23, 8]}
    material: grey_abs
    obj_id: 1
    pose: {t: [5, 0, 10], euler_xyz_deg: [10, -15, -40]}
  - name: part_c
    primitive: {type: box, size: [27, 15, 9]}
    material: brushed_steel
    obj_id: 2
    pose: {t: [40, -30, 4.5], euler_xyz_deg: [0, 0, 70]}
lights:
  - {type: rect, position: [0, 0, 600], target: [0, 0, 0], size: [300, 300], intensity: 6}
  - {type: environment, color: [1, 1, 1], intensity: 0.3}
