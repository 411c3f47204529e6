# Table 3-3 (Sec 3.6): the design optimisation, rerun with differential evolution (the thesis used a
# multi-island genetic algorithm for 600 steps). Maximise the largest terminal velocity in the band
# 1-3 MHz over E = 10-1000 MPa, d_s/L = 0.01-0.1, L = 100-500 um and rho_s = 1000-2000 kg/m^3; the
# frequency is the fifth parameter of the thesis, here found exactly for each design by the band's
# peak search (max over (design, f) = max over design of max over f). p = 60 kPa, mu = 0.02 Pa s,
# R_H = 25 um, droplet head (Table 3-1, phi_h = 180 deg), gamma = 0.
# Thesis optimum: E = 57.9 MPa, d_s/L = 0.093, L = 399 um, rho_s = 1865 kg/m^3, f = 2.93 MHz,
# v = 740.9 um/s (REPRODUCTION.md note A: that velocity is a round-off artefact of Eq 3.37).
title: "Table 3-3: optimised swimmer (differential evolution)"
command: beam1d
base:                                    # Table 3-3 initial swimmer; 401 band points seed the peak search
  fluid: {viscosity: 0.02 Pa*s}
  head: {radius: 25 um}
  flagellum: {length: 250 um, diameter_ratio: 0.1}
  material: {youngs_modulus: 200 MPa, density: 1200 kg/m^3, loss_factor: 0}
  actuation:
    band: {start: 1 MHz, stop: 3 MHz, points: 401}
    pressure: 60 kPa
    head_motion: droplet-phi90
optimise:
  maximise: v_max_um_s
  parameters:
    - {parameter: material.youngs_modulus, bounds: [10 MPa, 1000 MPa], scale: log}
    - {parameter: flagellum.diameter_ratio, bounds: [0.01, 0.1]}
    - {parameter: flagellum.length, bounds: [100 um, 500 um]}
    - {parameter: material.density, bounds: [1000 kg/m^3, 2000 kg/m^3]}
  seed: 1
  population: 10
  generations: 60
  tol: 0.01
