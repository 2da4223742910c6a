# A damped-free pendulum with a quadratic CLF candidate (the form of issue 6).
name: pendulum
state: [x1, x2]
input: [u]
input_box: [[-1, 1]]
parameters: {a: 0.5}
dynamics:
  - x2
  - -a*sin(x1) + u
clf:
  expression: x1^2 + x1*x2 + x2^2
defaults: {S: 1.0, s: 0.4, delta: 0.1}
