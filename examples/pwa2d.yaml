# A piecewise-affine CLF (issue 6, item 4) for the 2-D system x' = -x/2 + u, U = [-1, 1]^2:
# L is the interpolant of |x|^2 at the 33 x 33 grid vertices of [-4, 4]^2 (step 1/4), on the
# Delaunay triangulation of those vertices (pwa2d_mesh.txt, written by examples/make_pwa_mesh.py).
# Run: bounds-check --method obc --problem examples/pwa2d.yaml (report: pwa2d_report.md). L is
# undefined outside [-4, 4]^2, so Sstar (all of {L <= Lhat}) is not enclosed; the certificate
# stands on Sreach, the first proven shell (docs/theory.md 2.3.2).
name: pwa2d
state: [x1, x2]
input: [u1, u2]
input_box: [[-1, 1], [-1, 1]]
dynamics: [-x1/2 + u1, -x2/2 + u2]
clf:
  piecewise_affine: pwa2d_mesh.txt
defaults: {S: 1, s: 0.4, delta: 0.01, r: 0.1, alpha: 0.1}
