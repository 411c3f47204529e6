title: "Table 4-1: the eleven K expressions, regressed in afms's forms from points on the published curves"
# The K values behind Table 4-1 are only in Figs 4-9 to 4-13; table4-1-k.csv regenerates five points per row
# from the published expressions. Regressing them must give the published coefficients back (R^2 = 1):
# a check of the forms and their parameterisation, and a K-formula file (regression.yaml) that bar2d cases
# can use. configs/k-formulas/table4-1.yaml is the same set written by hand from the table.
k_points: table4-1-k.csv
regression:
  - {name: fig4-9-headless-Wz20, x: alpha, form: linear, points: k_points, set: fig4-9-headless-Wz20, second_moment: out_of_plane}
  - {name: fig4-9-headless-Wz40, x: alpha, form: linear, points: k_points, set: fig4-9-headless-Wz40, second_moment: out_of_plane}
  - {name: fig4-10-RH10-Wz20, x: alpha, form: linear, points: k_points, set: fig4-10-RH10-Wz20, second_moment: out_of_plane}
  - {name: fig4-10-RH10-Wz40, x: alpha, form: linear, points: k_points, set: fig4-10-RH10-Wz40, second_moment: out_of_plane}
  - {name: fig4-10-RH20-Wz20, x: alpha, form: linear, points: k_points, set: fig4-10-RH20-Wz20, second_moment: out_of_plane}
  - {name: fig4-10-RH20-Wz40, x: alpha, form: linear, points: k_points, set: fig4-10-RH20-Wz40, second_moment: out_of_plane}
  - {name: fig4-11-L400-RH20-Wz20, x: alpha, form: linear, points: k_points, set: fig4-11-L400-RH20-Wz20, second_moment: out_of_plane}
  - {name: fig4-12-taper, x: lambda, form: linear, points: k_points, set: fig4-12-taper, second_moment: out_of_plane}
  - {name: fig4-13-beta-f, x: beta, scale: 1e-6, form: rational, points: k_points, set: fig4-13-beta-f, second_moment: out_of_plane}
  - {name: fig4-13-beta-E, x: beta, scale: 1e-6, form: rational, points: k_points, set: fig4-13-beta-E, second_moment: out_of_plane}
  - {name: fig4-13-beta-mu, x: beta, scale: 1e-6, form: rational, points: k_points, set: fig4-13-beta-mu, second_moment: out_of_plane}
