# Fig 3-7: head amplitude against pressure at the two extreme frequencies (phi_i = 90 deg).
# Sec 3.2: intensities 0.125-3 W/cm^2 give 60-300 kPa through Eq 3.1.
title: "Fig 3-7: head amplitude vs pressure at 0.75 and 3.75 MHz"
fluid: {viscosity: 0.01 Pa*s}
head: {radius: 25 um}
actuation:
  frequency: 0.75 MHz
  pressure: 60 kPa
  head_motion: droplet-phi90
scan:
  parameter: actuation.pressure
  values: {start: 60 kPa, stop: 300 kPa, num: 25}
series:
  - {label: "f = 0.75 MHz", set: {actuation.frequency: 0.75 MHz}}
  - {label: "f = 3.75 MHz", set: {actuation.frequency: 3.75 MHz}}
