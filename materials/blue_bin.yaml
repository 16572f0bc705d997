# Blue polypropylene storage bin (the plain blue bin of the reference test set).
description: blue polypropylene bin, matte-satin
base_color: [0.03, 0.12, 0.42]
roughness: 0.55
metallic: 0.0
ior: 1.49
specular: 1.0
