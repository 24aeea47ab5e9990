schema: 1
name: pillow
description: a long pillow, sealed at its perimeter, inflated
geometry:
  units: mm
  outline:
    shape: rectangle
    center: [0, 0]
    size: [100, 20]
    seal_width: 3 mm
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
stages:
  - name: inflate
    pressure: 10 kPa
    until: converged
    duration: 1 s
outputs: [shape, volume]
