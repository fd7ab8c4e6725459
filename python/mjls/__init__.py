"""mjls: Markov jump linear systems for human-robot interaction.

The functions of the ``mjls`` command line, with Python arguments and results:

- ``design(problem, method="lqr"|"rr", steady_state=False)``: LQR-DMJLS or
  RR-DMJLS gains of a problem (path or dict in the problem-file schema);
- ``mode_radii(A)``, ``mss_radius(A, P)``, ``mss_stable(A, P, tol=1e-9)``:
  per-mode spectral radii and mean-square stability of x_{k+1} = A_theta x_k;
- ``stability(A, P, tol=1e-9)``: both criteria's three-valued verdicts (stable,
  unstable, undecided within tol + the radius's error bound of 1), with radii and bounds;
- ``dlqr(A, B, Q, R, N=None)`` -> ``K, S, E`` and ``dare(A, B, Q, R, S=None)`` ->
  ``X, L, G``: one system's steady-state LQR with MATLAB's and python-control's
  semantics, **u = -K x** (mjls's own gains, e.g. of ``design``, are u = K x);
- ``analyze(scenario=None, controller=None, case="variable", ...)``: the
  robustness study of the paper's Section 6 (``controller`` None: the
  scenario's ``controller:``, else LQR; ``scenario`` also as YAML text);
- ``identify(logs, scenario=None, modes=None|S|"auto", **options)``: human ankle
  J_h, C_h, K_h per mode; logs without a mode column need ``modes`` (HMM) and
  give ``labels`` (the decoded mode of every sample) too;
- ``personalize(logs, scenario=None, tune_evals=0, **options)``: from one
  person's logs to a certified safe impedance region (``mjls personalize``);
- ``tune(scenario=None, **options)``: design parameters for stability margin;
- ``simulate(scenario=None, duration=20.0, **options)``: a synthetic log of
  ``mjls simulate --log`` (columns as arrays, and the CSV text);
- ``export(scenario=None)``: the scenario's design problem as the YAML text of
  ``mjls export --problem`` (``design`` reads it back);
- ``calibrate(scenario=None, **options)``: the robot constants fitted to the
  paper's Table 3 gains (``mjls calibrate``);
- ``certify(scenario=None, plants=None, confidence=0.99, region="given"|"safe", **options)``:
  the Clopper-Pearson certificate of ``mjls certify`` for a person's plant distribution.

Results are the dicts of the CLI's ``--json`` output (matrices as 2-D NumPy
arrays). Bad input raises ``ValueError`` with the CLI's message; a numerical
failure raises ``mjls.NumericalError`` (its ``result`` attribute holds the
dict the CLI writes before it exits 3). Ctrl-C during ``analyze`` or ``tune``
raises ``KeyboardInterrupt``.
"""

from ._mjls import (NumericalError, analyze, calibrate, certify, dare, design, dlqr, export, identify, mode_radii,
                   mss_radius, mss_stable, personalize, simulate, stability, tune)

__all__ = ["NumericalError", "analyze", "calibrate", "certify", "dare", "design", "dlqr", "export", "identify", "mode_radii",
           "mss_radius", "mss_stable", "personalize", "simulate", "stability", "tune"]
