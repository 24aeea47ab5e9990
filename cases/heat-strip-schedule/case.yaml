schema: 1
name: heat-strip-schedule
description: "Issue 21's reference schedule on the heat strip: steady state, cool, heat to 170 degC, a 10 s pulse, cool; quadratic elements on a coarse mesh"
geometry:
  units: mm
  outline: {shape: rectangle, center: [0, 0], size: [60, 60], seal_width: 5 mm}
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
  overrides:
    heater: {emissivity: 0}
    sheet: {emissivity: 0}
    environment: {convection_edge: 0 W/m^2/K}
mesh: {size_max: 5 mm, size_min: 1.5 mm, grading: 10 mm}
stages:
  - {name: steady, pressure: -80 kPa, heaters: {strip: 1.5 W}, until: steady, duration: 10 s}
  - {name: cool1, pressure: -80 kPa, until: cooled, until_temperature: 60 degC, duration: 300 s}
  - {name: hot, pressure: -80 kPa, heaters: {strip: 1.5 W}, until: hot, until_temperature: 170 degC, duration: 100 s}
  - {name: pulse, pressure: -80 kPa, heaters: {strip: 1.5 W}, duration: 10 s}
  - {name: cool2, pressure: -80 kPa, until: cooled, until_temperature: 60 degC, duration: 300 s}
outputs: [temperature, heater_report]
solver:
  output_interval: 0 s
  electrothermal: {fidelity: sheet, order: 2, rtol: 1e-5}
