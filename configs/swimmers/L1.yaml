# Swimmer L1 (Sec 5.1, Fig 5-4): Phrozen resin, about 1 mm long and 0.3 mm thick (rectangular sections), in
# sodium polyacrylate of 0.1 Pa s (Sec 5.1), K = 94 at 100 Hz (Fig 5-17). Its other dimensions are only in
# Fig 5-4; afms ASSUMES a 0.3 mm cylinder head (R_H = 150 um) and a uniform 0.7 mm flagellum 0.1 mm wide. The
# material is the Phrozen master curve (configs/materials/phrozen.master.yaml, from SYNTHETIC DMA data) at the
# actuation frequency: a demonstration of the workflow, not a reproduction.
title: "Swimmer L1 (assumed dimensions), Phrozen master curve, K = 94"
fluid: {viscosity: 0.1 Pa*s, density: 1000 kg/m^3}
head: {shape: cylinder, radius: 150 um, reynolds_speed: 1 mm/s}
flagellum: {length: 700 um, section: rectangular, width: 100 um, depth: 300 um, taper: 0, second_moment: out_of_plane}
material: {from: ../materials/phrozen.master.yaml, at: actuation}
drag: {model: crft, K: 94}
actuation:
  frequency: 100 Hz
  force_y: {amplitude: 10 mN, phase: 0 deg}
  target_y0a: 110 um
numerics: {bars: 20, periods: 20, velocity_periods: 5}
