# Tuned by `mjls tune --controller rr --objective stable-fraction --optimizer nlopt:LN_COBYLA`: stable-fraction 0 -> 0.999091 on 100 plants per mode, 200 evaluations (max_iterations).
controller: rr
sample_time: 0.002
robot:
  K_s: 200000
  jacobian: 0.1
  J_plat: 0.05
  C_plat: 0.5
  J_m: 1.8e-05
  C_m: 1e-05
  J_p: 1e-06
  C_p: 0
  N_p: 1
  rho: 1256.6
human_modes:
  - {J_h: 0.08, C_h: 5, K_h: 200}
  - {J_h: 0.02, C_h: 0.5, K_h: 20}
transition: [[0.6, 0.4], [0.4, 0.6]]
lqr:
  Q_diag: [2.243171201552011, 339.36041639960337, 0.6542757325902433, 26831690.37476408]
  R: 47.70694581055516
  terminal: 10000000000
  horizon: 2500
rr:
  mu: 3574851911017.836
  alpha: 0.1235926593895432
  uncertainty:
    - H: [[4.2779313341325815e-06], [4.435360952860346e-09], [-2.2176804764304145e-13], [0]]
      E_F: [[-0.01784868648097427, -0.16581063485742772, 6.215548705576174e-24, -0]]
      E_B: [[2.7897126879022838]]
    - H: [[3.0720360538387056e-06], [3.1705794830570964e-09], [-1.5852897415286655e-13], [0]]
      E_F: [[0.002722031216003773, 2.004231604559186, 0, 0]]
      E_B: [[-0.10349809594943403]]
impedance:
  K_v: 50
  B_v: 1
  epsilon: 0.03
  reference: force
robustness:
  plants_per_mode: 1000
  relative_std: {J_h: 0.08, C_h: 0.2, K_h: 0.2}
  K_v: [0, 100]
  B_v: [0, 20]
  grid: [11, 11]
  seed: 20240601
  tolerance: 1e-09
simulation:
  controller: rr
  K_v: 50
  B_v: 1
  duration: 10
  seed: 7
  initial_mode: 1
  mean_dwell: [1, 1]
  reference: {amplitude: 0.2, frequency: 0.5}
  human_torque: {amplitude: [2, 0], frequency: 0.3}
  phi_m_feedback: true
