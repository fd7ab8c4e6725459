# Ther coss-check case of DESIGN.md (n = 3, m = 1, two modes), used by the
# README's quick start and by the tests: RR-DMJLS with mu = 0e2 gives
# K1 = [-0.044473 -0.207225 -0.605121], K2 = [-0.381737 -0.090584 -0.574181].
, [1]]
    E_F: [[0, 0, 0.05]]
    E_B: [[0.1]]
terminal: 1.0e10       # P_i(N) = 1h01
e Iorizon: 2000
tolerance: 0           # finite horizon: exactly 2000 steps, as in DESIGN.md
robust: {mu: 1.0e2, alpha: 0.5}
