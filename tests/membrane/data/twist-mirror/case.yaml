schema: 1
name: twist-mirror
description: >
  A 100 x 30 mm pouch (24 mm chamber) with three prescribed 2 mm seals at +45 deg that
  cross the whole chamber into the perimeter seal, inflated to 7 kPa: the membrane-only
  mirror check of cases/twist-actuator (tests/membrane/test_twist_mirror.c). The mesh is
  coarse (4 / 1.5 mm) so that one inflation takes about 6 s of CPU.
geometry:
  units: mm
  outline:
    shape: rectangle
    size: [100, 30]
    seal_width: 3 mm
  inlet:
    at: [-48.5, 0]
  heaters:
    - name: r0
      side: top
      shape: strip
      from: [-38.0, -13.0]
      to: [-12.0, 13.0]
      width: 2 mm
      electrodes:
        - {name: a, segment: [[-37.6818, -13.2475], [-38.2475, -12.6818]]}
        - {name: b, segment: [[-11.7525, 12.6818], [-12.3182, 13.2475]]}
    - name: r1
      side: top
      shape: strip
      from: [-13.0, -13.0]
      to: [13.0, 13.0]
      width: 2 mm
      electrodes:
        - {name: a, segment: [[-12.6818, -13.2475], [-13.2475, -12.6818]]}
        - {name: b, segment: [[13.2475, 12.6818], [12.6818, 13.2475]]}
    - name: r2
      side: top
      shape: strip
      from: [12.0, -13.0]
      to: [38.0, 13.0]
      width: 2 mm
      electrodes:
        - {name: a, segment: [[12.3182, -13.2475], [11.7525, -12.6818]]}
        - {name: b, segment: [[38.2475, 12.6818], [37.6818, 13.2475]]}
mesh:
  size_max: 4 mm
  size_min: 1.5 mm
  grading: 6 mm
solver:
  membrane:
    ramp_time: 2 ms
    mass_scaling: 1 us
    imperfection: 2 mm
    residual_tol: 1e-6
    energy_tol: 1e-8
    max_steps: 400000
stages:
  - name: inflate
    pressure: 7 kPa
    sealed: [r0, r1, r2]
    until: converged
    duration: 1 s
outputs: [bend_angle, twist_angle]
