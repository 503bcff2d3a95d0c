material: x
