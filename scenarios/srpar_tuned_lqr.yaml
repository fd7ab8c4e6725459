# Tuned by `mjls tune --controller lqr --objective stable-fraction --optimizer nlopt:LN_COBYLA`: stable-fraction 0.572149 -> 0.897603 on 100 plants per mode, 200 evaluations (max_iterations).
controller: lqr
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
  Q_diag: [1.3621047282685876, 70.47111854795531, 0.8793965804351832, 13270173.347928224]
  R: 13.599474423602818
  terminal: 10000000000
  horizon: 2500
rr:
  mu: 1000000000000
  alpha: 0.5
  uncertainty: derived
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
  controller: lqr
  K_v: 50
  B_v: 1
  duration: 10
  seed: 7
  initial_mode: 1
  mean_dwell: [1, 1]
  reference: {amplitude: 0.2, frequency: 0.5}
  human_torque: {amplitude: [2, 0], frequency: 0.3}
  phi_m_feedback: true
