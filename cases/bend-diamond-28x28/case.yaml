schema: 1
name: bend-diamond-28x28
description: >
  The paper's bending actuator, design 2: a 120 x 60 mm inflatable with a diamond
  heater of spans a x b = 28 x 28 mm and trace width 3 mm at its centre. The diamond
  is sealed under vacuum, left to cool until the seal sets, then the actuator is
  inflated to 15 kPa and bends. Reheating the diamond while inflated releases the seal
  (the peel load of the inflated chamber opens it once the bond is hot enough), and the
  actuator inflates straight again: the whole form / inflate / release cycle.
  The mesh is the cheapest whose inflated angle is within 0.5 deg of the finest mesh
  run (96.27 deg against 96.72 deg at 0.5 / 0.25 mm); the inflation is solved by
  Newton on the energy (quasi-static, certified stable), the release and the
  transition to the straight shape by the explicit solver (docs/membrane.md). About a
  minute on two cores.
geometry:
  units: mm                   # bare numbers in coordinate lists below are millimetres
  outline:
    shape: rectangle
    center: [0, 0]
    size: [120, 60]
    seal_width: 5 mm          # the heat-pressed perimeter band
  inlet:
    at: [-57.5, 0]            # in the perimeter band at the left end
  heaters:
    - name: diamond
      side: top
      shape: diamond
      center: [0, 0]
      span: [28 mm, 28 mm]
      width: 3 mm
      electrodes:             # a lead at each junction, as the paper's diamond heaters
        - {name: east,  segment: [[14, 0], [11.5, 0]]}
        - {name: north, segment: [[0, 14], [0, 11.5]]}
        - {name: west,  segment: [[-14, 0], [-11.5, 0]]}
        - {name: south, segment: [[0, -14], [0, -11.5]]}
materials:
  sheet: nylon-200d-tpu
  heater: copper-taffeta
  bond: tpu-bond
  environment: still-air
mesh:
  size_max: 1 mm              # far field; 3 / 0.75 mm inflates to 144.8 deg on the explicit
  size_min: 0.35 mm           # solver's fast ramp, 92.1 deg quasi-static (docs/membrane.md)
  grading: 6 mm
solver:
  membrane:                   # see docs/membrane.md, "Bending actuators"
    method: quasistatic       # the inflation by Newton with load continuation
    coarse_levels: 1          # its load path on a 2 / 0.7 mm mesh, Newton at 15 kPa here
    threads: 2                # the explicit stages; results do not depend on it
    ramp_time: 2 ms
    mass_scaling: 1 us
    imperfection: 0.2 mm
    residual_tol: 1e-6        # 1e-4 can stop on the unbuckled branch (docs/membrane.md)
    energy_tol: 1e-8
    max_steps: 200000
stages:
  - name: seal
    pressure: -80 kPa         # vacuum presses the sheets together
    heaters: {diamond: 3 W}
    duration: 30 s
  - name: cool
    pressure: -80 kPa
    until: set
    duration: 60 s
  - name: inflate
    pressure: 15 kPa
    until: converged
    duration: 5 s
  - name: release             # reheat while inflated: the seal opens
    pressure: 15 kPa
    heaters: {diamond: 3 W}
    until: released
    duration: 30 s
  - name: reinflate           # the released actuator takes its unsealed shape
    pressure: 15 kPa
    until: converged
    duration: 5 s
outputs: [seal_map, seal_width, transition_times, bend_angle]
