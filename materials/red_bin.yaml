# Red polypropylene bin (colour-coded storage).
description: red polypropylene bin, matte-satin
base_color: [0.45, 0.03, 0.02]
roughness: 0.55
metallic: 0.0
ior: 1.49
specular: 1.0
