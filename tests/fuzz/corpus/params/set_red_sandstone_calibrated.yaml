# Red sandstone, parallel-bonded disks, CALIBRATED at the paper's full resolution (res full: r_min
# 0.2 mm, ratio 1.5, porosity 0.16, about 21,100 disks and 47,400 bonds) against the intact laboratory
# test of the reference study ("Experimental Study on Mechanical Properties of Prefabricated
# Single-Cracked Red Sandstone under Uniaxial Compression", Research Article; README.md, References;
# Table 1: UCS 80.43 MPa, E 5.02 GPa). Same keys as red_sandstone.yaml (Table 3 as printed), which is
# kept unchanged; the coarse-resolution fit is red_sandstone_calibrated_quick.yaml.
#
# Why Table 3 cannot be used as printed: a parallel bond of modulus E_bar fails in tension at a bond
# strain sigma_c / E_bar, whatever its radius multiplier lambda. Table 3 gives 50 MPa / 35 GPa =
# 1.4e-3, so the specimen fails at about 0.2 % axial strain, while the measured UCS at the measured
# modulus needs 80.43 / 5020 = 1.6 % (the paper's own PFC2D intact specimen peaks at 1.81 %).
#
# The departure chosen: ONLY the two moduli change, by the same factor 3.15 / 35 = 0.09 (the
# bond/contact modulus ratio 1 of PFC practice is kept). The bond strengths are Table 3's, 50 +- 5 MPa.
#
# How it was found (one full-resolution run, then a similarity step). Start: the quick-resolution set
# (moduli 4.4 GPa, strengths 76.5 +- 7.65 MPa). Full-resolution intact run, seed 7, commit accb000:
#   /tmp/cleave -in examples/ucs_flaw/in.ucs -var alpha intact -var res full -var seed 7 \
#                -var params red_sandstone_calibrated_quick.yaml -threads 2
# gave a peak of 120.8 MPa at 1.83 % strain and E_t50 = 6.99 GPa (2,551 cracks, 2,051 tensile),
# 428,000 steps in 1,593 s on 2 threads. Quasi-statically, scaling every stiffness by k and every
# strength by s scales all forces by s and all displacements by s / k (friction and local damping are
# ratios), so the peak stress scales by s and the modulus by k:
#   k = 5.02 / 6.99 = 0.718 -> moduli 4.4 GPa x 0.718 = 3.16 GPa (3.15 used)
#   s = 80.43 / 120.8 = 0.666 -> strengths 76.5 MPa x 0.666 = 50.9 MPa, within 2 % of Table 3's 50 MPa,
#   so Table 3's 50 +- 5 MPa is kept: predicted peak 120.8 x 50 / 76.5 = 79.0 MPa (target 80.43),
#   E 6.99 x 3.15 / 4.4 = 5.00 GPa (target 5.02), peak strain about 1.7 %.
# The check is the intact row of the full-resolution sweep (examples/ucs_flaw/results.csv).
material: red sandstone
source: Table 3 of the reference study with both moduli recalibrated to Table 1 (intact UCS, E) at full resolution, seed 7
params:
  # --- Table 3, unchanged ---
  rmin: 0.2mm            # minimum particle radius
  rratio: 1.5            # r_max / r_min
  density: 2400          # kg/m^3 (particle density)
  friction: 0.4          # particle friction coefficient
  pb_kratio: 1.5         # parallel-bond stiffness ratio kn_bar/ks_bar
  pb_tensile: 50MPa      # parallel-bond tensile strength
  pb_tensile_sd: 5MPa    #   standard deviation (Table 3: 50 +- 5)
  pb_shear: 50MPa        # parallel-bond cohesion (shear strength)
  pb_shear_sd: 5MPa      #   standard deviation
  # --- Table 3 value CHANGED by the calibration ---
  pb_emod: 3.15GPa       # Table 3: 35 GPa. Sets E_t50 (target 5.02 GPa), see the header
  # --- not stated in the paper ---
  contact_emod: 3.15GPa  # = pb_emod (PFC practice, as red_sandstone.yaml)
  contact_kratio: 1.5    # as the bond's; 3.0 changed peak and E by < 2 % (quick run v04)
  pb_lambda: 1.0         # PFC default
  pb_beta: 1.0           # Potyondy and Cundall (2004); beta 0 makes shear cracks outnumber tensile ones
  damping: 0.7           # PFC's default local damping coefficient
  porosity: 0.16         # 2D area porosity of PFC2D rock models
  gap: 0.02mm            # installation gap: 10 % of r_min
  platen_speed: 0.10     # m/s per platen (strain rate 2.0/s), the fastest of those measured that is
                         #   quasi-static: halving it changes the full-resolution intact peak (seed 7)
                         #   by -1.3 % (79.94 MPa at 0.10, 78.87 at 0.05); halving 0.08 by -0.3 %
                         #   (79.07, 78.83 at 0.04); halving 0.12 by -2.0 % (80.32, 78.70 at 0.06),
                         #   too close to the 2 % limit (bench/RESULTS.md, "Quasi-static loading").
  dt_safety: 1.0         # `timestep auto` fraction of the critical time step (the deck's default is 0.8).
                         #   Stable to 1.8x, unstable at 2.0x. 1.0 against 0.8 at full resolution, 0.10 m/s:
                         #   intact peak -0.4 % (seed 7: 79.94 -> 79.64 MPa) and -0.5 % (seed 8:
                         #   81.17 -> 80.74), 0 degrees +0.03 % (seed 7), 45 degrees seed 8 58.45 MPa
                         #   against 58.69 / 59.66 / 59.88 at 0.7 / 0.8 / 0.9 (the crack path's own
                         #   scatter); the stress-strain curves agree to 0.01 % until cracking starts.
                         #   20 % fewer steps (bench/RESULTS.md, "Quasi-static loading").
  seed: 7                # packing seed
