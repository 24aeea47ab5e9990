schema: 1
name: inverse-tri-diamond
description: >
  Inverse design of the paper's tri-diamond (Fig. 5C-D): three diamond heaters of
  height b = 28 mm and trace width t = 3 mm on a 120 x 60 mm inflatable, whose spans a
  are chosen so that sealing each diamond alone and inflating to 15 kPa bends the
  actuator to 90, 110 and 130 degrees. Each evaluation is the membrane only: the
  diamond is taken as an already set seal (sealed: [diamond]), as in
  cases/bend-diamond-14x28. `r2i2 inverse cases/inverse-tri-diamond`.
geometry:
  units: mm
  outline:
    shape: rectangle
    center: [0, 0]
    size: [120, 60]
    seal_width: 5 mm
  inlet:
    at: [-57.5, 0]
  heaters:
    - name: diamond
      side: top
      shape: diamond
      center: [0, 0]
      span: [28 mm, 28 mm]
      width: 3 mm
      electrodes:             # the east and west leads move with the span (ties below)
        - {name: east,  segment: [[14, 0], [13.6, 0]]}
        - {name: north, segment: [[0, 14], [0, 13.6]]}
        - {name: west,  segment: [[-14, 0], [-13.6, 0]]}
        - {name: south, segment: [[0, -14], [0, -13.6]]}
materials:
  sheet: nylon-200d-tpu
  heater: copper-taffeta
  bond: tpu-bond
  environment: still-air
mesh:
  size_max: 3 mm
  size_min: 1 mm
  grading: 6 mm
solver:
  membrane:
    ramp_time: 2 ms
    mass_scaling: 1 us
    imperfection: 0.2 mm
    residual_tol: 1e-6        # as cases/bend-diamond-*: 1e-4 can stop on the unbuckled branch
    energy_tol: 1e-8
    max_steps: 400000
    increments: 10            # load continuation (docs/membrane.md, "Load continuation and
                              # the bend angle"): the angle becomes a smooth function of a
stages:
  - name: inflate
    pressure: 15 kPa
    sealed: [diamond]
    until: converged
    duration: 1 s
outputs: [bend_angle]
inverse:
  variables:
    - name: a                 # the diamond's span along the actuator
      key: geometry.heaters[0].span[0]
      lower: 14 mm            # the scan (docs/inverse.md): the angle rises monotonically with a
      upper: 56 mm            # from 83.7 deg (14 mm) to 136.0 deg (56 mm); 10 mm bends back to 88.3
      start: 32.3 mm
      resolution: 0.1 mm      # designs closer than this are one design (cache key)
    - {name: east_outer, key: "geometry.heaters[0].electrodes[0].segment[0][0]", equals: a, scale: 0.5}
    - {name: east_inner, key: "geometry.heaters[0].electrodes[0].segment[1][0]", equals: a, scale: 0.5, offset: -0.4 mm}
    - {name: west_outer, key: "geometry.heaters[0].electrodes[2].segment[0][0]", equals: a, scale: -0.5}
    - {name: west_inner, key: "geometry.heaters[0].electrodes[2].segment[1][0]", equals: a, scale: -0.5, offset: 0.4 mm}
  targets:                    # warm starts: the scan interpolated linearly between its neighbours
    - {name: theta90,  angle: 90 deg,  start: {a: 19.0 mm}}   # 14 mm: 83.70, 21 mm: 92.57 deg
    - {name: theta110, angle: 110 deg, start: {a: 32.3 mm}}   # 28 mm: 99.6, 35 mm: 116.67 deg
    - {name: theta130, angle: 130 deg, start: {a: 50.0 mm}}   # 42 mm: 122.03, 56 mm: 136.00 deg
  measure: membrane.bend_angle.included
  optimizer:
    seed: 7
    hops: 2
    step: 0.05                # of the range: about 1 mm, 1-2.5 deg near the starts
    temperature: 25           # deg^2, the objective's unit
    budget: 6                 # distinct designs per target (one run: ~80 s CPU)
    local_iterations: 5
    tolerance: 1 deg
    jobs: 2
