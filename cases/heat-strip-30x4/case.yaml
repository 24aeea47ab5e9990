schema: 1
name: heat-strip-30x4
description: >
  The paper's cyclic-test geometry: a 60 mm square inflatable with a 30 x 4 mm strip
  heater of copper taffeta at its centre, electrodes across the two ends. Heated at
  1.5 W for 30 s under -80 kPa of vacuum (sheets pressed together), then cooled for 30 s
  with the power off.
geometry:
  units: mm
  outline:
    shape: rectangle
    center: [0, 0]
    size: [60, 60]
    seal_width: 5 mm
  inlet:
    at: [-27.5, 0]
  heaters:
    - name: strip
      side: top
      shape: strip
      from: [-15, 0]
      to: [15, 0]
      width: 4 mm
      electrodes:
        - {name: west, segment: [[-15, -2], [-15, 2]]}
        - {name: east, segment: [[15, -2], [15, 2]]}
materials:
  sheet: nylon-200d-tpu
  heater: copper-taffeta
  bond: tpu-bond
  environment: still-air
mesh:
  size_max: 3 mm
  size_min: 0.25 mm
  grading: 6 mm
stages:
  - name: heat
    pressure: -80 kPa
    heaters: {strip: 1.5 W}
    duration: 30 s
  - name: cool
    pressure: -80 kPa
    duration: 30 s
outputs: [temperature, heater_report]
solver:
  output_interval: 1 s
  electrothermal:
    fidelity: sheet
