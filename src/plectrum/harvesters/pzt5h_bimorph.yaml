# A commercial-style PZT-5H bimorph bender: brass shim between two PZT-5H plates over its whole
# length (a "2-layer bender" of the catalogues), plucked at the tip by a rotor with four
# plectra. Ceramic: CTS 3203HD (a PZT-5H), "PZT5A & 5H Materials Technical Data (Typical
# Values)", CTS Corp. (https://dtsheet.com/doc/1396950/3195std---cts-corp.): density
# 7.87 g/cm^3, d31 = -320 pm/V, Y11^E = 6.2e10 N/m^2, K33^T = 3800. The beam's permittivity
# is the plane-stress one, eps33_bar = K33^T eps0 - d31^2 Y11^E = 33.65 - 6.35 = 27.3 nF/m
# (computed from the datasheet values by plectrum from eps33t_relative and d31).
# Shim: brass, 105 GPa, 8500 kg/m^3 (handbook values). Geometry and damping are a design
# choice, not a datasheet's: 40 mm x 10 mm, 0.10 mm shim, 0.19 mm plates, zeta = 1 %.
name: "PZT-5H bimorph"
source: "CTS 3203HD datasheet (ceramic); brass handbook values; geometry a design choice"
layers: 2
substrate:
  length_mm: 40.0
  width_mm: 10.0
  thickness_mm: 0.10
  density_kg_m3: 8500.0
  youngs_modulus_gpa: 105.0
piezo:
  length_mm: 40.0
  width_mm: 10.0
  thickness_mm: 0.19
  density_kg_m3: 7870.0
  youngs_modulus_gpa: 62.0
  d31_pm_v: 320.0
  eps33t_relative: 3800.0
damping_ratio: 0.01
rotor:
  radius_mm: 20.0
  kappa: 200.0
  plectra: 4
  rpm: [60.0, 1200.0]
load_kohm: 47.0
limits:
  max_contact_force_n: 2.0
  max_tip_displacement_mm: 2.0
  max_strain: 5.0e-4      # a common allowable for PZT-5H in bending (tension side)
