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
  bond: fuzz-card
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
name: tpu-bond
kind: bond
description: The thermoplastic polyurethane resin that bonds two sheets when molten under pressure
properties:
  flow_onset:
    value: 165 degC
    source: "TPU DSC melting onset; the paper seals at 180 degC"
  full_melt:
    value: 180 degC
    source: "paper, Sec. II-B: peel tests at 180 degC, above the resin melting point"
  activation_energy:
    value: 131 kJ/mol
    source: "TPU flow activation energy, Hentschel and Muenstedt 2001"
  healing_time:
    value: 0.5 s
    source: assumed (calibrated so that the default cases form a seal in seconds at a few watts)
  peel_table:
    x: [23 degC, 180 degC]
    y: [1.4 N/mm, 0.2 N/mm]
    source: "ratio 7:1 from the paper's T-peel tests, Fig. 3C; the absolute level is assumed"
  fracture_energy_ratio:
    value: 1
    source: "symmetric T-peel with inextensible arms: G = 2F/b, so G_c = 2 F/b (ratio 1)"
  cohesive_strength:
    value: 2 MPa
    source: assumed (peak traction of a fully bonded cold seal; sets the cohesive length)
