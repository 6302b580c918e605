half_spaces:
  - {name: ground, normal: [0, 0, 1], offset: 0.0}
boxes:
  - {name: step, center: [1.0, 0, 0.05], half_extents: [0.2, 0.5, 0.05], rpy: [0, 0, 0.1]}
spheres:
  - {name: bump, center: [0.5, 0.1, -0.05], radius: 0.08}
