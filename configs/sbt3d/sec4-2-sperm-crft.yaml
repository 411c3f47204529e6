title: "The Sec 4.2 sperm-like swimmer with a sphere head, CRFT with the K that matches the 3D model (K = 1.076, out-of-plane I)"
# sec4-2-sperm.yaml's swimmer with CRFT instead of 3D hydrodynamics: the same sphere head (Eq 4.40), and the K
# that makes CRFT's V_ave equal the 3D model's at y0a = 20 um (k-study-fit-out_of_plane.yaml, row
# sperm-like-sec4-2), under the convention of the thesis's K values (note H). Used by fig4-20-crft.yaml.
fluid: {viscosity: 0.1 Pa*s}
head: {shape: sphere, radius: 20 um}
flagellum: {length: 200 um, section: rectangular, width: 20 um, depth: 20 um, taper: 0.9, second_moment: out_of_plane}
material: {youngs_modulus: 10 MPa, viscosity: 10 Pa*s}
drag: {model: crft, K: 1.076}
actuation:
  frequency: 1000 Hz
  force_y: {amplitude: 4 uN, phase: 0 deg}
  target_y0a: 20 um
numerics: {bars: 20, periods: 25, velocity_periods: 5}
