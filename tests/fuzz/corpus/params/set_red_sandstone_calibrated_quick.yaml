# Red sandstone, parallel-bonded disks, CALIBRATED AT res quick (particles 3x the paper's; the deck's
# default for res quick) against the intact laboratory test of the reference study ("Experimental
# Study on Mechanical Properties of Prefabricated Single-Cracked Red Sandstone under Uniaxial
# Compression", Research Article; README.md, References; Table 1: UCS 80.43 MPa, E 5.02 GPa).
# Same keys as red_sandstone.yaml (Table 3 as printed), which is kept unchanged.
#
# Why Table 3 cannot be used as printed: a parallel bond of modulus E_bar fails in tension at a bond
# strain sigma_c / E_bar, whatever its radius multiplier lambda (its stress is E_bar times its strain).
# Table 3 gives 50 MPa / 35 GPa = 1.4e-3, so the specimen fails at about 0.14-0.2 % axial strain, while
# the measured UCS at the measured modulus needs 80.43 / 5020 = 1.6 % (the paper's own PFC2D intact
# specimen peaks at 1.81 %). Ten runs varying only the unstated parameters (contact modulus and
# stiffness ratio, lambda, beta, gap) never gave a peak stress above 2.5e-3 of the tangent modulus
# against the 1.6e-2 needed (examples/ucs_intact/README.md, runs v01-v07 and c04-c07).
#
# The departure chosen (the smallest found that meets both targets, see the calibration table):
#   * both moduli scaled by the same factor 4.4/35 = 0.126 (sets E; the bond/contact modulus ratio of
#     1, PFC practice and this project's Table-3 reading, is kept);
#   * both bond strengths scaled by 76.5/50 = 1.53 with the same 10 % scatter (sets the peak);
# so the bond failure strain sigma_c / E_bar becomes 76.5 MPa / 4.4 GPa = 1.7e-2, of the order the
# paper's own result (78.73 MPa at 1.81 % strain) implies. Tensile = shear strength, the 10 % coefficient of
# variation, friction, stiffness ratio, particle size and density stay as in Table 3; every unstated
# value stays as in red_sandstone.yaml.
# Quick-resolution result, mean of packing seeds 7, 8, 9 (runs c09): peak 80.0 MPa (target 80.43),
# E_t50 5.13 GPa (target 5.02), peak strain 1.72 %; seed to seed the peak scatters by +-7 % (75.0, 86.8,
# 78.3 MPa), commit 0e34d9d; at 23a1d3e (floating-point sums ordered differently) 79.4 MPa and 5.15 GPa
# (72.7, 87.3, 78.3 MPa). See examples/ucs_intact/README.md.
# Valid for `res quick` only: at `res full` (porosity 0.16, 4.5 bonds per disk) the same set gives a
# peak of 120.8 MPa and E_t50 6.99 GPa (seed 7); the full-resolution fit made from that run is
# red_sandstone_calibrated.yaml.
material: red sandstone
source: Table 3 of the reference study with moduli and bond strengths recalibrated to Table 1 (intact UCS, E), res quick, seeds 7-9
params:
  # --- Table 3, unchanged ---
  rmin: 0.2mm            # minimum particle radius
  rratio: 1.5            # r_max / r_min
  density: 2400          # kg/m^3 (particle density)
  friction: 0.4          # particle friction coefficient
  pb_kratio: 1.5         # parallel-bond stiffness ratio kn_bar/ks_bar
  # --- Table 3 values CHANGED by the calibration ---
  pb_emod: 4.4GPa        # Table 3: 35 GPa. Scaled with contact_emod so that E_t50 = 5.1 GPa (target 5.02);
                         #   runs c03 (4.5 GPa: 5.19), c06 (4.4 GPa: 4.91), c08 (4.94), c09 (5.13)
  pb_tensile: 76.5MPa    # Table 3: 50 MPa. Sets the peak (80.43 MPa target): runs c03 (77: 73.4 MPa),
                         #   c06 (84: 83.8), c08 (81: 80.4 for seed 7 but 86.2 over seeds 7-9, s08, s09),
                         #   c09 (76.5: 80.0 over seeds 7-9)
  pb_tensile_sd: 7.65MPa #   10 % scatter, as Table 3's 50 +- 5
  pb_shear: 76.5MPa      # Table 3: 50 MPa; kept equal to the tensile strength, as in Table 3
  pb_shear_sd: 7.65MPa   #   10 % scatter, as Table 3
  # --- not stated in the paper ---
  contact_emod: 4.4GPa   # = pb_emod (PFC practice, as red_sandstone.yaml); lowering it alone (run v01)
                         #   or with lambda (v05, v06) softens the specimen but also weakens it
  contact_kratio: 1.5    # as the bond's; 3.0 changed peak and E by < 2 % (run v04)
  pb_lambda: 1.0         # PFC default; 0.5 halves the strength with Table 3 (run v03)
  pb_beta: 1.0           # Potyondy and Cundall (2004); beta 0 is stronger (+26-47 %, runs v02, c07) but
                         #   makes shear cracks outnumber tensile ones about 4:1, against the paper's
                         #   tensile-dominated cracking, so it is not used to gain strength
  damping: 0.7           # PFC's default local damping coefficient
  porosity: 0.16         # 2D area porosity of PFC2D rock models (res quick packs at + 0.03)
  gap: 0.02mm            # installation gap: 10 % of r_min; 0.05 mm: +26 % peak with Table 3 (v07) but
                         #   no gain at the calibrated moduli (c05)
  platen_speed: 0.05     # m/s per platen (strain rate 1/s); halving it changes the quick intact peak by
                         #   -1.2 % over seeds 7-9 (runs q, examples/ucs_intact/README.md)
  seed: 7                # packing seed
