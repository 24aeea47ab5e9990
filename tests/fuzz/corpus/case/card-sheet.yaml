schema: 1
name: fuzz
geometry:
  units: mm
  tolerance: 0.05 mm
  outline:
    shape: rectangle
    center: [0, 0]
    size: [100, 60]
    angle: 5 deg
    seal_width: 5 mm
  heaters:
    - name: h
      side: top
      shape: strip
      from: [-20, 0]
      to: [20, 0]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-20, -1.5], [-20, 1.5]]}
        - {name: b, segment: [[20, -1.5], [20, 1.5]], terminal: negative}
materials:
  sheet: fuzz-card
mesh:
  size_max: 4 mm
  size_min: 1 mm
  grading: 5 mm
  min_angle_warn: 25 deg
  optimize: false
stages:
  - name: heat
    pressure: -80 kPa
    heaters: {h: 2 W}
    duration: 10 s
  - name: cool
    until: cooled
    until_temperature: 40 degC
    duration: 60 s
  - name: inflate
    pressure: 15 kPa
    sealed: [h]
    until: converged
    duration: 5 s
outputs: [temperature, current, heater_report, seal_map, shape, volume, stress]

#--- card
schema: 1
name: nylon-200d-tpu
kind: sheet
description: Thermoplastic-impregnated nylon 200D heat-sealable fabric (Seattle Fabrics)
properties:
  youngs_modulus:
    value: 510 MPa
    source: "paper, Sec. II: uniaxial quasi-static tensile test, Fig. 3A"
  poisson_ratio:
    value: 0.38
    source: "paper, Sec. IV-A: value used in the ABAQUS model"
  thickness:
    value: 0.15 mm
    source: assumed (typical 200D TPU-coated nylon)
  density:
    value: 1100 kg/m^3
    source: assumed (nylon 6,6 1140 kg/m^3, TPU 1100-1200 kg/m^3)
  thermal_conductivity:
    value: 0.25 W/m/K
    source: "nylon/TPU handbook values (nylon 0.25, TPU 0.19-0.25 W/m K)"
  specific_heat:
    value: 1700 J/kg/K
    source: "nylon/TPU handbook values (nylon 1670, TPU 1800 J/kg K)"
  emissivity:
    value: 0.9
    source: "tables: polymer fabrics 0.88-0.95"
