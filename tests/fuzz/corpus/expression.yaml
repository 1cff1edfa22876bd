params: {k: 2, T: 0.5}
blocks:
  c: {type: constant, value: [1, 2]}
  e: {type: expression, inputs: [u], dx: ["-k * x[0] + u[1]^2"], x0: [1], y: ["x[0] * sin(u[0])", "max(u[0], t)"]}
  l: {type: layer, n_x: 1, order: 2, f: ["(eta[0] - mu[0]^3) / T"], g_y: ["exp(mu[0])"]}
  p: {type: selector, indices: [0]}
  g: {type: generalizer, order: 2, rate: 50}
wires: [c.out -> e.u, e.y -> p.in, p.out -> l.prior, p.out -> g.in, g.out -> l.y]
