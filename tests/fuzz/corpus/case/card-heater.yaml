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
  heater: fuzz-card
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
name: copper-taffeta
kind: heater
description: Copper-plated polyester taffeta conductive fabric (Less EMF Inc.), laser-cut heater
properties:
  sheet_resistance:
    value: 0.05 ohm/sq
    source: "paper, Sec. II (manufacturer's value)"
  tcr:
    value: 0.0039 1/K
    source: assumed (bulk copper; the plating dominates conduction)
  reference_temperature:
    value: 20 degC
    source: "temperature of the sheet resistance value (manufacturer's data at room temperature)"
  thickness:
    value: 0.08 mm
    source: assumed (typical copper taffeta 0.08-0.10 mm)
  areal_mass:
    value: 0.080 kg/m^2
    source: assumed (typical copper taffeta 70-90 g/m^2)
  specific_heat:
    value: 1100 J/kg/K
    source: assumed (mass-weighted polyester 1200 and copper 385 J/kg K)
  sheet_conductance:
    value: 1.46e-4 W/K
    source: "Wiedemann-Franz law, L0 T / R_s = 2.44e-8 W ohm/K^2 x 300 K / 0.05 ohm"
  emissivity:
    value: 0.1
    source: "tables: oxidised/plated copper 0.05-0.2"
