schema: 1
name: bend-diamond-42x28-converged
description: >
  The paper's bending actuator, design 3: a 120 x 60 mm inflatable with a diamond
  seal band of spans a x b = 42 x 28 mm and trace width 3 mm at its centre, taken
  as already sealed, inflated to 15 kPa until the membrane is at rest. On its
  converged setting: design 2's mesh, within 0.35 deg of the finest mesh run
  (0.5 / 0.25 mm: 121.91 deg). It runs on the quasi-static solver with two coarse
  levels (121.56 deg, about 25 s on two loaded cores; README.md).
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
      span: [42 mm, 28 mm]
      width: 3 mm
      electrodes:
        - {name: east,  segment: [[21.0, 0], [20.6, 0]]}
        - {name: north, segment: [[0, 14], [0, 13.6]]}
        - {name: west,  segment: [[-21.0, 0], [-20.6, 0]]}
        - {name: south, segment: [[0, -14], [0, -13.6]]}
materials:
  sheet: nylon-200d-tpu
  heater: copper-taffeta
  bond: tpu-bond
  environment: still-air
mesh:
  size_max: 1 mm            # far field
  size_min: 0.35 mm         # at seal and heater edges
  grading: 6 mm
solver:
  membrane:
    method: quasistatic       # Newton on the energy, certified stable (docs/membrane.md)
    coarse_levels: 2          # the load path on a 4 / 1.4 mm mesh, Newton at 15 kPa on 2 / 0.7 mm and here
    # the explicit method's settings (--set solver.membrane.method=explicit):
    ramp_time: 50 ms          # one slow ramp (design 2's; not checked for this design)
    increments: 1
    mass_scaling: 1 us
    imperfection: 0.2 mm
    residual_tol: 1e-6
    energy_tol: 1e-8
    max_steps: 400000
    threads: 2                # results do not depend on it (to the bit); set
                              # OMP_WAIT_POLICY=passive on a shared machine
stages:
  - name: inflate
    pressure: 15 kPa
    sealed: [diamond]
    until: converged
    duration: 1 s
outputs: [shape, bend_angle, twist_angle, volume, stress]
