schema: 1
name: bend-diamond-28x28-converged
description: >
  The paper's bending actuator, design 2: a 120 x 60 mm inflatable with a diamond
  seal band of spans a x b = 28 x 28 mm and trace width 3 mm at its centre, taken
  as already sealed, inflated to 15 kPa until the membrane is at rest. The seal
  buckles the inflated actuator and it bends. This is the cheapest mesh whose bend
  angle is within 0.5 deg of the finest mesh run (docs/membrane.md, "The
  cheapest converged mesh"). It runs on the quasi-static solver with one coarse
  level, the cheaper of the two methods for this answer (97.2466 deg, about 30 s;
  the explicit slow load, --set solver.membrane.method=explicit, gives 97.2450 deg
  in about 55 s; docs/performance.md).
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
  size_max: 1 mm            # far field (1.2 mm: 0.56 deg below the finest mesh, 97.46 deg)
  size_min: 0.35 mm         # at seal and heater edges (0.5 mm: 0.65 deg below it)
  grading: 6 mm
solver:
  membrane:
    method: quasistatic       # Newton on the energy, certified stable (docs/membrane.md)
    coarse_levels: 1          # the load path on a 2 / 0.7 mm mesh, Newton at 15 kPa here:
                              # the direct path's state to 1e-4 deg in a third of its time
    # the explicit method's settings (--set solver.membrane.method=explicit):
    ramp_time: 50 ms          # one slow ramp: 50, 60, 80 and 160 ms end on one state
                              # (97.25-97.29 deg); 40 ms on another (docs/membrane.md)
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
