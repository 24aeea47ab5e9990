schema: 1
name: inverse-surface-recover
description: >
  The surface objective of r2i2 inverse on a cheap case: recover the diamond span a of
  the 40 x 16 mm inflatable (tests/opt/data/tiny, ~1 s a run) from the inflated shape of
  a run at a = 14 mm (target/). The objective is the mean squared angle between the
  simulated and the target mid-surface normals at 20 x 8 sample points, after the best
  rotation. Start at a = 22 mm.
      r2i2 run cases/inverse-surface-recover/target
      r2i2 inverse cases/inverse-surface-recover
geometry:
  units: mm
  outline:
    shape: rectangle
    center: [0, 0]
    size: [40, 16]
    seal_width: 2 mm
  inlet:
    at: [-19, 0]
  heaters:
    - name: diamond
      side: top
      shape: diamond
      center: [0, 0]
      span: [10 mm, 10 mm]
      width: 2 mm
      electrodes:
        - {name: east,  segment: [[5, 0], [3.5, 0]]}
        - {name: west,  segment: [[-5, 0], [-3.5, 0]]}
materials:
  sheet: nylon-200d-tpu
  heater: copper-taffeta
  bond: tpu-bond
  environment: still-air
mesh:
  size_max: 2 mm
  size_min: 1.5 mm
  grading: 4 mm
solver:
  membrane:
    ramp_time: 1 ms
    mass_scaling: 2 us
    imperfection: 0.1 mm
    residual_tol: 1e-3
    energy_tol: 1e-5
    max_steps: 20000
stages:
  - name: inflate
    pressure: 15 kPa
    sealed: [diamond]
    until: converged
    duration: 1 s
outputs: [bend_angle]
inverse:
  objective: surface
  surface: {grid: [20, 8], align: rotation}
  variables:
    - {name: a, key: "geometry.heaters[0].span[0]", lower: 8 mm, upper: 24 mm, start: 22 mm, resolution: 0.5 mm}
    - {name: east_outer, key: "geometry.heaters[0].electrodes[0].segment[0][0]", equals: a, scale: 0.5}
    - {name: east_inner, key: "geometry.heaters[0].electrodes[0].segment[1][0]", equals: a, scale: 0.5, offset: -1.5 mm}
    - {name: west_outer, key: "geometry.heaters[0].electrodes[1].segment[0][0]", equals: a, scale: -0.5}
    - {name: west_inner, key: "geometry.heaters[0].electrodes[1].segment[1][0]", equals: a, scale: -0.5, offset: 1.5 mm}
  targets:
    - {name: recover, surface: {fields: target/results/fields.h5}}
  optimizer: {seed: 3, hops: 2, step: 0.3, temperature: 4, budget: 14, tolerance: 0.001 deg, jobs: 2}
