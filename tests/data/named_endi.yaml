# A problem file that calls itself `endi`, with ENDI's dimensions and input box but other dynamics
# (phi3' = -phi3 instead of phi1 eta2 - eta1 phi2) and another CLF: it must not get the built-in
# ENDI's shortcuts (tests/clf/capabilities_test.cc, tests/verify/endi_shortcut_test.cc).
name: endi
state: [p1, p2, p3, e1, e2]
input: [u1, u2]
input_box: [[-1, 1], [-1, 1]]
dynamics:
  - e1
  - e2
  - -p3
  - u1
  - u2
clf:
  expression: p1^2 + p2^2 + p3^2 + e1^2 + e2^2 + p1*e1 + p2*e2
defaults: {S: 1.0, s: 0.4, delta: 0.1}
