# Brown corrugated cardboard: nearly Lambertian, weak sheen.
description: brown cardboard
base_color: [0.42, 0.30, 0.18]
roughness: 0.9
metallic: 0.0
ior: 1.5
specular: 0.3
