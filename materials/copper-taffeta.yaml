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
  youngs_modulus:
    value: 500 MPa
    source: "assumed (woven polyester taffeta at small strain along the yarns, 0.3-1 GPa; the Silpoxy bond layer adds little); read only with solver.membrane.heater_laminate: on"
  emissivity:
    value: 0.1
    source: "tables: oxidised/plated copper 0.05-0.2"
