schema: 1
name: heat-diamond-28x28
description: >
  The bending actuator's diamond heater (spans 28 x 28 mm, trace 3 mm, a lead at each
  of its four junctions) on the 120 x 60 mm inflatable, heated at 3 W for 30 s under
  -80 kPa of vacuum, then cooled until the interface is below the resin flow onset.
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
  size_max: 4 mm
  size_min: 0.5 mm
  grading: 6 mm
stages:
  - name: heat
    pressure: -80 kPa
    heaters: {diamond: 3 W}
    duration: 30 s
  - name: cool
    pressure: -80 kPa
    until: cooled
    until_temperature: 165 degC
    duration: 60 s
outputs: [temperature, heater_report]
solver:
  output_interval: 1 s
