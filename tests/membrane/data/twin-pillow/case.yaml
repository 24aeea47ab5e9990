schema: 1
name: twin-pillow
description: >
  Two 47 x 14 mm pillows side by side, split by a pre-patterned 3 mm seal band across the
  middle; the inlet feeds the left one; the right one is an empty pocket
geometry:
  units: mm
  outline:
    shape: rectangle
    center: [0, 0]
    size: [100, 20]
    seal_width: 3 mm
  inlet:
    at: [-48.5, 0]
  seals:
    - name: middle
      shape: strip
      from: [0, -10]
      to: [0, 10]
      width: 3 mm
materials:
  sheet: nylon-200d-tpu
  heater: copper-taffeta
  bond: tpu-bond
  environment: still-air
mesh:
  size_max: 2 mm
  size_min: 2 mm
solver:
  membrane:
    ramp_time: 1 ms
    residual_tol: 1e-4
    energy_tol: 1e-6
    chambers: inlet
stages:
  - name: inflate
    pressure: 10 kPa
    until: converged
    duration: 1 s
outputs: [shape, volume]
