# Red sandstone, PFC2D parallel-bond meso-parameters of the reference study
# ("Experimental Study on Mechanical Properties of Prefabricated Single-Cracked Red Sandstone under
# Uniaxial Compression", Research Article; README.md, References), its Table 3, and every parameter
# the paper leaves unstated.
# Read by decks with `read_params red_sandstone.yaml`; each leaf of `params:` becomes an index variable
# (so `-var NAME VALUE` on the command line overrides it, which is how calibration runs work).
# Values carry unit suffixes; cleave converts them to SI.
material: red sandstone
source: Table 3 of the reference study; unstated values chosen as commented
params:
  # --- stated in the paper (Table 3) ---
  rmin: 0.2mm            # minimum particle radius
  rratio: 1.5            # r_max / r_min
  density: 2400          # kg/m^3 (particle density)
  friction: 0.4          # particle friction coefficient
  pb_emod: 35GPa         # parallel-bond modulus E_bar
  pb_kratio: 1.5         # parallel-bond stiffness ratio kn_bar/ks_bar
  pb_tensile: 50MPa      # parallel-bond normal (tensile) strength, mean
  pb_tensile_sd: 5MPa    #   and standard deviation
  pb_shear: 50MPa        # parallel-bond shear strength, mean
  pb_shear_sd: 5MPa      #   and standard deviation
  # --- not stated in the paper: chosen here ---
  contact_emod: 35GPa    # contact (particle) modulus: PFC practice sets it equal to the bond modulus
  contact_kratio: 1.5    # contact stiffness ratio, as the bond's
  pb_lambda: 1.0         # radius multiplier: PFC default (bond as wide as the smaller particle)
  pb_beta: 1.0           # moment contribution factor: Potyondy and Cundall (2004)
  damping: 0.7           # PFC's default local damping coefficient
  porosity: 0.16         # 2D area porosity used in PFC2D rock models (Potyondy and Cundall 2004)
  gap: 0.2MPa
  platen_speed: 0.05     # m/s per platen; quasi-static check in examples/ucs_flaw/README.md
  seed: 7                # packing seed
