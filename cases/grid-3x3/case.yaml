schema: 1
name: grid-3x3
description: >
  The paper's simulated 3 x 3 grid (Fig. 5E): a 120 mm square inflatable with nine unit
  cells, each carrying three straight seal patterns (heater strips 3 mm wide): one along
  x, one along y and one along the cell's diagonal, arranged as an open right triangle
  (the strips do not touch, so no cell is closed off). Each stage seals all nine patterns
  of one direction (taken as already sealed) and inflates to 15 kPa from flat: three
  configurations, three topographies. The paper gives no dimensions for this grid; these
  are this case's choice (cases/grid-3x3/README.md).
geometry:
  units: mm
  outline:
    shape: rectangle
    size: [120, 120]
    seal_width: 5 mm
  inlet:
    at: [-57.5, 0]
  heaters:
    - name: x11
      side: top
      shape: strip
      from: [-43, -47]
      to: [-32, -47]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-42.5, -48.2], [-42.5, -45.8]]}
        - {name: b, segment: [[-32.5, -48.2], [-32.5, -45.8]]}
    - name: y11
      side: top
      shape: strip
      from: [-47, -43]
      to: [-47, -32]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-45.8, -42.5], [-48.2, -42.5]]}
        - {name: b, segment: [[-45.8, -32.5], [-48.2, -32.5]]}
    - name: d11
      side: top
      shape: strip
      from: [-29.95, -42.05]
      to: [-42.05, -29.95]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-29.45, -40.85], [-31.15, -42.55]]}
        - {name: b, segment: [[-40.85, -29.45], [-42.55, -31.15]]}
    - name: x21
      side: top
      shape: strip
      from: [-7, -47]
      to: [4, -47]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-6.5, -48.2], [-6.5, -45.8]]}
        - {name: b, segment: [[3.5, -48.2], [3.5, -45.8]]}
    - name: y21
      side: top
      shape: strip
      from: [-11, -43]
      to: [-11, -32]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-9.8, -42.5], [-12.2, -42.5]]}
        - {name: b, segment: [[-9.8, -32.5], [-12.2, -32.5]]}
    - name: d21
      side: top
      shape: strip
      from: [6.05, -42.05]
      to: [-6.05, -29.95]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[6.55, -40.85], [4.85, -42.55]]}
        - {name: b, segment: [[-4.85, -29.45], [-6.55, -31.15]]}
    - name: x31
      side: top
      shape: strip
      from: [29, -47]
      to: [40, -47]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[29.5, -48.2], [29.5, -45.8]]}
        - {name: b, segment: [[39.5, -48.2], [39.5, -45.8]]}
    - name: y31
      side: top
      shape: strip
      from: [25, -43]
      to: [25, -32]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[26.2, -42.5], [23.8, -42.5]]}
        - {name: b, segment: [[26.2, -32.5], [23.8, -32.5]]}
    - name: d31
      side: top
      shape: strip
      from: [42.05, -42.05]
      to: [29.95, -29.95]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[42.55, -40.85], [40.85, -42.55]]}
        - {name: b, segment: [[31.15, -29.45], [29.45, -31.15]]}
    - name: x12
      side: top
      shape: strip
      from: [-43, -11]
      to: [-32, -11]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-42.5, -12.2], [-42.5, -9.8]]}
        - {name: b, segment: [[-32.5, -12.2], [-32.5, -9.8]]}
    - name: y12
      side: top
      shape: strip
      from: [-47, -7]
      to: [-47, 4]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-45.8, -6.5], [-48.2, -6.5]]}
        - {name: b, segment: [[-45.8, 3.5], [-48.2, 3.5]]}
    - name: d12
      side: top
      shape: strip
      from: [-29.95, -6.05]
      to: [-42.05, 6.05]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-29.45, -4.85], [-31.15, -6.55]]}
        - {name: b, segment: [[-40.85, 6.55], [-42.55, 4.85]]}
    - name: x22
      side: top
      shape: strip
      from: [-7, -11]
      to: [4, -11]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-6.5, -12.2], [-6.5, -9.8]]}
        - {name: b, segment: [[3.5, -12.2], [3.5, -9.8]]}
    - name: y22
      side: top
      shape: strip
      from: [-11, -7]
      to: [-11, 4]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-9.8, -6.5], [-12.2, -6.5]]}
        - {name: b, segment: [[-9.8, 3.5], [-12.2, 3.5]]}
    - name: d22
      side: top
      shape: strip
      from: [6.05, -6.05]
      to: [-6.05, 6.05]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[6.55, -4.85], [4.85, -6.55]]}
        - {name: b, segment: [[-4.85, 6.55], [-6.55, 4.85]]}
    - name: x32
      side: top
      shape: strip
      from: [29, -11]
      to: [40, -11]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[29.5, -12.2], [29.5, -9.8]]}
        - {name: b, segment: [[39.5, -12.2], [39.5, -9.8]]}
    - name: y32
      side: top
      shape: strip
      from: [25, -7]
      to: [25, 4]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[26.2, -6.5], [23.8, -6.5]]}
        - {name: b, segment: [[26.2, 3.5], [23.8, 3.5]]}
    - name: d32
      side: top
      shape: strip
      from: [42.05, -6.05]
      to: [29.95, 6.05]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[42.55, -4.85], [40.85, -6.55]]}
        - {name: b, segment: [[31.15, 6.55], [29.45, 4.85]]}
    - name: x13
      side: top
      shape: strip
      from: [-43, 25]
      to: [-32, 25]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-42.5, 23.8], [-42.5, 26.2]]}
        - {name: b, segment: [[-32.5, 23.8], [-32.5, 26.2]]}
    - name: y13
      side: top
      shape: strip
      from: [-47, 29]
      to: [-47, 40]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-45.8, 29.5], [-48.2, 29.5]]}
        - {name: b, segment: [[-45.8, 39.5], [-48.2, 39.5]]}
    - name: d13
      side: top
      shape: strip
      from: [-29.95, 29.95]
      to: [-42.05, 42.05]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-29.45, 31.15], [-31.15, 29.45]]}
        - {name: b, segment: [[-40.85, 42.55], [-42.55, 40.85]]}
    - name: x23
      side: top
      shape: strip
      from: [-7, 25]
      to: [4, 25]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-6.5, 23.8], [-6.5, 26.2]]}
        - {name: b, segment: [[3.5, 23.8], [3.5, 26.2]]}
    - name: y23
      side: top
      shape: strip
      from: [-11, 29]
      to: [-11, 40]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-9.8, 29.5], [-12.2, 29.5]]}
        - {name: b, segment: [[-9.8, 39.5], [-12.2, 39.5]]}
    - name: d23
      side: top
      shape: strip
      from: [6.05, 29.95]
      to: [-6.05, 42.05]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[6.55, 31.15], [4.85, 29.45]]}
        - {name: b, segment: [[-4.85, 42.55], [-6.55, 40.85]]}
    - name: x33
      side: top
      shape: strip
      from: [29, 25]
      to: [40, 25]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[29.5, 23.8], [29.5, 26.2]]}
        - {name: b, segment: [[39.5, 23.8], [39.5, 26.2]]}
    - name: y33
      side: top
      shape: strip
      from: [25, 29]
      to: [25, 40]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[26.2, 29.5], [23.8, 29.5]]}
        - {name: b, segment: [[26.2, 39.5], [23.8, 39.5]]}
    - name: d33
      side: top
      shape: strip
      from: [42.05, 29.95]
      to: [29.95, 42.05]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[42.55, 31.15], [40.85, 29.45]]}
        - {name: b, segment: [[31.15, 42.55], [29.45, 40.85]]}
materials:
  sheet: nylon-200d-tpu
  heater: copper-taffeta
  bond: tpu-bond
  environment: still-air
mesh:
  size_max: 6 mm
  size_min: 2.5 mm
  grading: 3 mm
solver:
  membrane:
    ramp_time: 2 ms           # pseudo-time of the smooth load ramp
    mass_scaling: 1 us        # target step (docs/membrane.md: what this buys and costs)
    imperfection: 0.2 mm      # seeded bow that picks the buckling direction
    residual_tol: 1e-4
    energy_tol: 1e-6
    max_steps: 300000
stages:
  - name: seal-x              # every pattern along x sealed
    pressure: 15 kPa
    sealed: [x11, x21, x31, x12, x22, x32, x13, x23, x33]
    until: converged
    duration: 1 s
  - name: seal-y              # every pattern along y sealed (new seals between inflated sheets: they restart from flat)
    pressure: 15 kPa
    sealed: [y11, y21, y31, y12, y22, y32, y13, y23, y33]
    until: converged
    duration: 1 s
  - name: seal-diagonal       # every diagonal pattern sealed
    pressure: 15 kPa
    sealed: [d11, d21, d31, d12, d22, d32, d13, d23, d33]
    until: converged
    duration: 1 s
outputs: [shape, bend_angle, twist_angle, volume, stress]
