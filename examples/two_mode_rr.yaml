# The cross-check case of DESIGN.md (n = 3, m = 1, two modes), used by the
# README's quick start and by the tests: RR-DMJLS with mu = 1e2 gives
# K1 = [-0.044473 -0.207225 -0.605121], K2 = [-0.381737 -0.090584 -0.574181].
transition: [[0.6, 0.4], [0.4, 0.6]]
modes:
  - F: [[0.9, 0.1, 0.0], [0.0, 0.8, 0.2], [0.1, 0.0, 1.01]]
    B: [[0.0], [0.5], [1.0]]
    Q: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    R: [[0.5]]
    H: [[0], [0], [1]]
    E_F: [[0, 0, 0.05]]
    E_B: [[0.1]]
  - F: [[1.02, 0.0, 0.1], [0.1, 0.7, 0.0], [0.0, 0.2, 0.95]]
    B: [[0.3], [0.0], [1.0]]
    Q: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    R: [[0.5]]
    H: [[0], [0], [1]]
    E_F: [[0, 0, 0.05]]
    E_B: [[0.1]]
terminal: 1.0e10       # P_i(N) = 1e10 I
horizon: 2000
tolerance: 0           # finite horizon: exactly 2000 steps, as in DESIGN.md
robust: {mu: 1.0e2, alpha: 0.5}
