# The nonholonomic integrator with its closed-form CLF (docs/theory.md 6.2, example E5):
#   L(phi) = (rho - |phi3|)^2 + phi3^2,  rho = sqrt(phi1^2 + phi2^2).
# Must give the same values as the built-in problem `ni` (tests/clf/problem_file_test.cc). `rho` is
# a Euclidean norm of state coordinates, so the gradients are Clarke enclosures (unit ball at
# rho = 0, docs/problem_files.md) and LipL is finite. The main job still ends INCONCLUSIVE on wbar:
# near the phi3 axis no constant input decreases L on a whole box, and the built-in `ni` certifies
# only through its closed-form feedback bound w_NI (clf/ni_problem.h), which a file cannot give.
name: ni-file
state: [p1, p2, p3]
input: [w1, w2]
input_box: [[-1, 1], [-1, 1]]
dynamics:
  - w1
  - w2
  - p1*w2 - p2*w1
clf:
  let:
    rho: sqrt(p1^2 + p2^2)
  expression: (rho - abs(p3))^2 + p3^2
defaults: {S: 1, s: 0.4, delta: 0.1, r: 0.1, alpha: 0.1}
