schema: 1
name: bend-diamond-28x28-sealed
description: >
  The paper's bending actuator, design 2: a 120 x 60 mm inflatable with a diamond
  seal band of spans a x b = 28 x 28 mm and trace width 3 mm at its centre, taken
  as already sealed, inflated to 15 kPa until the membrane is at rest. The seal
  buckles the inflated actuator and it bends.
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
      electrodes:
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
  size_max: 3 mm            # the cheap demonstration mesh: 99.6 deg, not converged; the
  size_min: 1 mm            # converged: 97.5 deg (0.5 / 0.25 mm); the cheapest run within
                            # 0.5 deg of it is cases/bend-diamond-28x28-converged (1 / 0.35 mm,
                            # 97.25 deg, ~30 s quasi-static with one coarse level; docs/membrane.md)
  grading: 6 mm
solver:
  membrane:
    ramp_time: 2 ms           # pseudo-time of the smooth load ramp
    mass_scaling: 1 us        # target step (docs/membrane.md: what this buys and costs)
    imperfection: 0.2 mm      # seeded bow that picks the buckling direction
    residual_tol: 1e-6        # 1e-4 can stop on the unbuckled branch; 1e-8 changes the
                              # angle by < 0.01 deg (docs/membrane.md)
    energy_tol: 1e-8
    max_steps: 400000
    increments: 10            # load continuation: 10 relaxed increments (docs/membrane.md,
                              # "Load continuation and the bend angle"): 3.4 deg spread over
                              # three meshes instead of 30 deg, for 5x the steps
stages:
  - name: inflate
    pressure: 15 kPa
    sealed: [diamond]
    until: converged
    duration: 1 s
outputs: [shape, bend_angle, twist_angle, volume, stress]
