title: "A tethered filament heaved with its angle clamped: Sp = 2, c_par / c_perp = 1/2"
# The benchmark of tethered-filament codes (issue #14): the root is held in x and y, heaved by y0a sin wt,
# its angle clamped (theta0a = 0); thrust_N is the period-mean fluid force along the body, tip -> head.
# E I = c_perp omega L^4 / Sp^4 with c_perp = 2 Pa s, omega = 2 pi 10 Hz, L = 100 um, Sp = 2: 7.854e-16 N m^2.
# tests/test_tethered.py checks thrust_N against the clamped-free beam's small-amplitude closed form.
fluid: {viscosity: 1 mPa*s}
head: {shape: none}
flagellum: {length: 100 um, section: circular, width: 1 um, bending_stiffness: 7.85398163397e-16 N*m^2}
material: {viscosity: 0 Pa*s}
drag: {model: coefficients, c_par: 1 Pa*s, c_perp: 2 Pa*s}
actuation: {frequency: 10 Hz, head_motion: {y0a: 1 um, theta0a: 0 rad, tethered: true}}
numerics: {bars: 40, periods: 5, velocity_periods: 1}
