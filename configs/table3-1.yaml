# Table 3-1: head heave and pitch amplitudes (Eq 3.2) of the droplet head for the three incidence
# angles, at 60 kPa and 1.94 MHz, beside the fluid-particle amplitude of Eq 3.3.
title: "Table 3-1: droplet-head amplitudes at 60 kPa, 1.94 MHz"
fluid: {viscosity: 0.02 Pa*s}
head: {radius: 25 um}
actuation:
  frequency: 1.94 MHz
  pressure: 60 kPa
  head_motion: droplet-phi90
series:
  - {label: "phi_i = 90 deg", set: {actuation.head_motion: droplet-phi90}}
  - {label: "phi_i = 89.983 deg", set: {actuation.head_motion: droplet-phi89.983}}
  - {label: "phi_i = 90.017 deg", set: {actuation.head_motion: droplet-phi90.017}}
