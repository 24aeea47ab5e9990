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
    y: [0.7 N/mm, 0.1 N/mm]
    source: "ratio 7:1 from the paper's T-peel tests, Fig. 3C; the absolute level is assumed, chosen so that a seal reheated to 180 degC releases under the paper's 7 kPa (peel load 2 p R = 280 J/m^2 at R = 20 mm) while a cold one holds 15 kPa"
  fracture_energy_ratio:
    value: 1
    source: "symmetric T-peel with inextensible arms: G = 2F/b, so G_c = 2 F/b (ratio 1)"
  cohesive_strength:
    value: 2 MPa
    source: assumed (peak traction of a fully bonded cold seal; sets the cohesive length)
