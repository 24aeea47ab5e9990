schema: 1
name: inverse-tiny
description: >
  A cheap inverse design for the cli test: a 40 x 16 mm inflatable with a prescribed
  diamond seal of height 10 mm on a 2 mm mesh, one target angle, a budget of 4 designs.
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
  variables:
    - {name: a, key: "geometry.heaters[0].span[0]", lower: 8 mm, upper: 24 mm, start: 10 mm, resolution: 0.5 mm}
    - {name: east_outer, key: "geometry.heaters[0].electrodes[0].segment[0][0]", equals: a, scale: 0.5}
    - {name: east_inner, key: "geometry.heaters[0].electrodes[0].segment[1][0]", equals: a, scale: 0.5, offset: -1.5 mm}
    - {name: west_outer, key: "geometry.heaters[0].electrodes[1].segment[0][0]", equals: a, scale: -0.5}
    - {name: west_inner, key: "geometry.heaters[0].electrodes[1].segment[1][0]", equals: a, scale: -0.5, offset: 1.5 mm}
  targets:
    - {name: bent, angle: 170 deg}
  optimizer: {seed: 3, hops: 1, step: 0.3, temperature: 4, budget: 4, tolerance: 0.01 deg, jobs: 2}
