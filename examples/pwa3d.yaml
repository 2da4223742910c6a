# A piecewise-affine CLF in 3-D: x' = u, U = [-1, 1]^3, L = |x|_1 sampled at the 9^3 grid vertices
# of [-2, 2]^3 (step 1/2), Delaunay-triangulated (pwa3d_mesh.txt, examples/make_pwa_mesh.py).
name: pwa3d
state: [x1, x2, x3]
input: [u1, u2, u3]
input_box: [[-1, 1], [-1, 1], [-1, 1]]
dynamics: [u1, u2, u3]
clf:
  piecewise_affine: pwa3d_mesh.txt
defaults: {S: 1, s: 0.4, delta: 0.1, r: 0.1, alpha: 0.1}
