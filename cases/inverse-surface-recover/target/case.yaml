schema: 1
name: inverse-surface-recover-target
description: >
  The target surface of cases/inverse-surface-recover: the 40 x 16 mm inflatable of
  tests/opt/data/tiny with its diamond span a = 14 mm (leads at +-a/2 and +-(a/2 - 1.5 mm),
  as the ties of the inverse section put them). Run it first; its results/fields.h5 is the
  target the inverse design matches.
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
      span: [14 mm, 10 mm]
      width: 2 mm
      electrodes:
        - {name: east,  segment: [[7, 0], [5.5, 0]]}
        - {name: west,  segment: [[-7, 0], [-5.5, 0]]}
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
outputs: [shape, bend_angle]
