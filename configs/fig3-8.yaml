# Fig 3-8: head amplitude against frequency at the two extreme pressures (phi_i = 90 deg), the
# intensities 0.125 and 3 W/cm^2 of clinical ultrasound (Sec 3.2, Eq 3.1).
title: "Fig 3-8: head amplitude vs frequency at 0.125 and 3 W/cm^2"
fluid: {viscosity: 0.01 Pa*s}
head: {radius: 25 um}
actuation:
  band: {start: 0.75 MHz, stop: 3.75 MHz, points: 301}
  intensity: 0.125 W/cm^2
  head_motion: droplet-phi90
series:
  - {label: "I = 0.125 W/cm^2", set: {actuation.intensity: 0.125 W/cm^2}}
  - {label: "I = 3 W/cm^2", set: {actuation.intensity: 3 W/cm^2}}
