# Black conductive (ESD) polypropylene bin: dark, slightly glossy.
description: black ESD polypropylene bin
base_color: [0.025, 0.025, 0.027]
roughness: 0.4
metallic: 0.0
ior: 1.49
specular: 1.0
