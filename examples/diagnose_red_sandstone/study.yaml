# Where does the PFC2D parallel-bond model of the reference study fail against the red-sandstone
# measurements, and which physical effect explains it?
#   cleave diagnose study.yaml -j 2            (report/ in the working directory)
#   cleave calibrate study.yaml --with strength_heterogeneity -j 2 -o report_calibrate --cache report/runs
# (README.md: what it finds)
name: red_sandstone
measurements: measurements.yaml
model:
  params: ../../potentials/red_sandstone.yaml   # Table 3 of the paper and the choices it leaves open
  # Small, fast specimens (quick resolution: each run takes about a second): 0.4 x the lab geometry
  # (20 x 40 mm, 6 mm flaw, 20 mm disc) with 0.6-0.9 mm disks (a few hundred), a flaw at least 2.4 mm wide
  # (more than a particle diameter, 1.2-1.8 mm) so that it is a real open gap: a thinner slot deletes a
  # broken row of particles that the packing bridges, and hardly weakens the specimen.
  geometry_scale: 0.4
  min_flaw_width: 2.4mm
  vars: {rmin: 0.6mm, porosity: 0.2}
  loading: {platen_speed: 0.1}                  # quasi-static (all tests at the same rate)
free:
  pb_emod: {min: 1GPa, max: 100GPa, log: true, tie: [contact_emod]}   # PFC practice: contact modulus = bond modulus
  pb_tensile: {min: 5MPa, max: 150MPa, log: true, tie: [pb_shear, pb_tensile_sd, pb_shear_sd]}
error:
  floors: {peak_strength: {rel: 0.05}, tensile_strength: {rel: 0.05}}   # small specimens: 5 %
