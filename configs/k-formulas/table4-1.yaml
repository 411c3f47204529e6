# Table 4-1 of the thesis as a K-formula file (drag.K: {from: configs/k-formulas/table4-1.yaml, name: ...}).
# The coefficients are the published ones, typed from the table; misprints read as: "7a", "90a", "72a",
# "86a" are alpha; the E row's "+106/(6+7.78)" is (... + 106)/(beta + 7.78); the mu row's "+41.4/(beta+0.89)"
# closes the numerator's bracket. alpha = W_y / L (x_range: the table's W_y0 ranges over L). beta is
# mu f / E in units of 1e-6 (scale 1e-6): the Fig 4-3 swimmer has mu f / E = 1e-5, i.e. beta = 10, inside
# the table's 5-20, and all three beta rows give K = 5.15-5.29 there, the K = 5.2 of Sec 4.7.
# second_moment: out_of_plane is inferred (REPRODUCTION.md, note H): the thesis's K values hold only with
# I = W_y W_z^3 / 12. configs/fsi/table4-1.yaml regresses points regenerated from these formulas and
# tests/test_fitk.py checks that it gives the same coefficients back. One entry is not published:
# fig4-10-RH10-Wz20-read-70alpha, our reading of row 3's "7a" as 70 alpha (its source says why).
afms: k-formulas
formulas:
- name: fig4-9-headless-Wz20
  x: alpha
  scale: 1.0
  form: linear
  coefficients:
    a: -104.0
    b: 6.08
  x_range:
  - 0.05
  - 0.07
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): L = 200 um, no head, W_z = 20
    um, W_y0 = 10-14 um, lambda = 0, f = 1 kHz, E = 10 MPa, mu = 0.1 Pa s'
- name: fig4-9-headless-Wz40
  x: alpha
  scale: 1.0
  form: linear
  coefficients:
    a: -204.0
    b: 15.32
  x_range:
  - 0.05
  - 0.07
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): L = 200 um, no head, W_z = 40
    um, W_y0 = 10-14 um, lambda = 0'
- name: fig4-10-RH10-Wz20
  x: alpha
  scale: 1.0
  form: linear
  coefficients:
    a: 7.0
    b: -0.72
  x_range: &id001
  - 0.05
  - 0.07
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): L = 200 um, R_H = 10 um, W_z
    = 20 um, W_y0 = 10-14 um, lambda = 0'
- name: fig4-10-RH10-Wz20-read-70alpha
  x: alpha
  scale: 1.0
  form: linear
  coefficients:
    a: 70.0
    b: -0.72
  x_range: *id001
  drag: crft
  second_moment: out_of_plane
  source: 'afms''s reading of Table 4-1 row 3 (not published as such): ''7a'' taken
    as 70 alpha, since Sec 4.6 says R_H hardly changes the K-alpha curve and 70 alpha
    - 0.72 lies within 11 % of the R_H = 20 um row (72 alpha - 0.5) over alpha = 0.05-0.07,
    while 7 alpha - 0.72 is negative there'
- name: fig4-10-RH10-Wz40
  x: alpha
  scale: 1.0
  form: linear
  coefficients:
    a: 90.0
    b: 3.32
  x_range:
  - 0.05
  - 0.07
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): L = 200 um, R_H = 10 um, W_z
    = 40 um, W_y0 = 10-14 um, lambda = 0'
- name: fig4-10-RH20-Wz20
  x: alpha
  scale: 1.0
  form: linear
  coefficients:
    a: 72.0
    b: -0.5
  x_range:
  - 0.05
  - 0.07
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): L = 200 um, R_H = 20 um, W_z
    = 20 um, W_y0 = 10-14 um, lambda = 0'
- name: fig4-10-RH20-Wz40
  x: alpha
  scale: 1.0
  form: linear
  coefficients:
    a: 86.0
    b: 3.84
  x_range:
  - 0.05
  - 0.07
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): L = 200 um, R_H = 20 um, W_z
    = 40 um, W_y0 = 10-14 um, lambda = 0'
- name: fig4-11-L400-RH20-Wz20
  x: alpha
  scale: 1.0
  form: linear
  coefficients:
    a: 39.27
    b: 3.854
  x_range:
  - 0.05
  - 0.1
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): L = 400 um, R_H = 20 um, W_z
    = 20 um, W_y0 = 20-40 um, lambda = 0'
- name: fig4-12-taper
  x: lambda
  scale: 1.0
  form: linear
  coefficients:
    a: -1.29
    b: 6.43
  x_range:
  - 0.1
  - 0.9
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): L = 200 um, R_H = W_z = W_y0
    = 20 um, lambda = 0.1-0.9 (effective K)'
- name: fig4-13-beta-f
  x: beta
  scale: 1.0e-06
  form: rational
  coefficients:
    a: 0.036
    b: 2.4
    c: 24.5
    d: 0.12
  x_range:
  - 5.0
  - 70.0
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): Fig 4-3 swimmer (lambda = 0.9),
    f = 500-7000 Hz'
- name: fig4-13-beta-E
  x: beta
  scale: 1.0e-06
  form: rational
  coefficients:
    a: 0.087
    b: -2.07
    c: 106.0
    d: 7.78
  x_range:
  - 1.4286
  - 33.333
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): Fig 4-3 swimmer (lambda = 0.9),
    E = 3-70 MPa'
- name: fig4-13-beta-mu
  x: beta
  scale: 1.0e-06
  form: rational
  coefficients:
    a: 0.016
    b: 1.4
    c: 41.4
    d: 0.89
  x_range:
  - 5.0
  - 70.0
  drag: crft
  second_moment: out_of_plane
  source: 'thesis Table 4-1 (published coefficients): Fig 4-3 swimmer (lambda = 0.9),
    mu = 0.05-0.7 Pa s'
