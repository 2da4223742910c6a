# A piecewise-affine CLF (issue 6, item 4) for the 2-D single integrator x' = u, U = [-1, 1]^2:
# L = |x1| + |x2| given by its values at the 33 x 33 grid vertices of [-4, 4]^2 (step 1/4), on the
# Delaunay triangulation of those vertices (pwa2d_mesh.txt, written by examples/make_pwa_mesh.py).
# Every simplex gradient is (+-1, +-1): Lip_L = sqrt(2) exactly, and min over u of <g, u> = -2.
name: pwa2d
state: [x1, x2]
input: [u1, u2]
input_box: [[-1, 1], [-1, 1]]
dynamics: [u1, u2]
clf:
  piecewise_affine: pwa2d_mesh.txt
defaults: {S: 1, s: 0.4, delta: 0.1, r: 0.1, alpha: 0.1}
