# The seed's case study (docs/theory.md 6.1-6.3) as a problem file: the extended nonholonomic double
# integrator with the backstepping CLF L(x) = min over lambda of G(x; lambda).
# Must give the same results as the built-in problem `endi` (tests/clf/problem_file_test.cc).
name: endi-file
state: [p1, p2, p3, e1, e2]
input: [u1, u2]
input_box: [[-1, 1], [-1, 1]]
dynamics:
  - e1
  - e2
  - p1*e2 - e1*p2
  - u1
  - u2
clf:
  min_over: {name: lam, range: [0, 2*pi]}
  let:
    c: cos(lam)
    s: sin(lam)
    F: p1^2 + p2^2 + 2*p3^2 - 2*p3*(p1*c + p2*s)
    k1: -2*p1 + 2*p3*c + 4*p2*p3 - 2*p1*p2*c - 2*p2^2*s
    k2: -2*p2 + 2*p3*s - 4*p1*p3 + 2*p1^2*c + 2*p1*p2*s
  expression: F + ((e1 - k1)^2 + (e2 - k2)^2) / 2
defaults: {S: sqrt(1.31), s: 0.4, delta: 0.25, r: 0.1, alpha: 0.1}
