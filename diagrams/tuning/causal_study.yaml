# The thesis' causal-state tuning problem and its fix (ch. 6.2.2, fig. 6.6-6.9, eq. 6.1):
# the hierarchical controller on the box with the circle command (v = 0.2 m/s,
# omega = 0.4 rad/s at t = 1 s), kappa_v and the coefficient c on the message from the
# bottom layer varied, everything else as tuned in diagrams/hierarchical.yaml (c = 0.05,
# kappa_v = 20). Once with the thesis' discrete loop (both layers forward Euler at
# 500 Hz) and once with continuous beliefs (CVODE), to tell instabilities of the
# controller from instabilities of explicit Euler. Without sensor noise, so the
# convergence times are those of the loop.
#   aidrive study diagrams/tuning/causal_study.yaml -j1
study: tuning_causal
title: "Causal states: kappa_v and the coefficient c (thesis ch. 6.2.2)"
intro: docs/results_intro_tuning_causal.md
figures: docs/figures
report: docs/results/tuning_causal.md
logs: runs/tuning_causal
run_figures: false
defaults:
  diagram: diagrams/hierarchical.yaml
  set: [plant.on_box=true, plant.encoder_noise=0, plant.gyro_noise=0, plant.accel_noise=0,
        log.rate=250]
runs:
  - {name: c1-kv1, group: "c = 1: kappa_v = 1, 3, 4 (fig. 6.6-6.8)", set: [top.c=1, top.kappa_v=1]}
  - {name: c1-kv3, group: "c = 1: kappa_v = 1, 3, 4 (fig. 6.6-6.8)", set: [top.c=1, top.kappa_v=3]}
  - {name: c1-kv4, group: "c = 1: kappa_v = 1, 3, 4 (fig. 6.6-6.8)", set: [top.c=1, top.kappa_v=4]}
  - {name: c0.1-kv4, group: "c = 0.1 and the final c = 0.05 (fig. 6.9)", set: [top.c=0.1, top.kappa_v=4]}
  - {name: c0.05-kv4, group: "c = 0.1 and the final c = 0.05 (fig. 6.9)", set: [top.c=0.05, top.kappa_v=4]}
  - {name: c0.05-kv20, group: "c = 0.1 and the final c = 0.05 (fig. 6.9)", set: [top.c=0.05, top.kappa_v=20]}
  - {name: c1-kv6,  group: "c = 1: where the 500 Hz loop diverges", set: [top.c=1, top.kappa_v=6]}
  - {name: c1-kv8,  group: "c = 1: where the 500 Hz loop diverges", set: [top.c=1, top.kappa_v=8]}
  - {name: c1-kv9,  group: "c = 1: where the 500 Hz loop diverges", set: [top.c=1, top.kappa_v=9]}
  - {name: c1-kv10, group: "c = 1: where the 500 Hz loop diverges", set: [top.c=1, top.kappa_v=10]}
  - {name: c1-kv12, group: "c = 1: where the 500 Hz loop diverges", set: [top.c=1, top.kappa_v=12]}
  - {name: c0.1-kv40,  group: "c = 0.1: where the 500 Hz loop diverges", set: [top.c=0.1, top.kappa_v=40]}
  - {name: c0.1-kv60,  group: "c = 0.1: where the 500 Hz loop diverges", set: [top.c=0.1, top.kappa_v=60]}
  - {name: c0.1-kv70,  group: "c = 0.1: where the 500 Hz loop diverges", set: [top.c=0.1, top.kappa_v=70]}
  - {name: c0.1-kv80,  group: "c = 0.1: where the 500 Hz loop diverges", set: [top.c=0.1, top.kappa_v=80]}
  - {name: c0.1-kv100, group: "c = 0.1: where the 500 Hz loop diverges", set: [top.c=0.1, top.kappa_v=100]}
  - {name: cvode-c1-kv1,    group: "continuous beliefs (CVODE), c = 1", set: [time.solver=cvode-bdf, top.include=tuning/loop_continuous.yaml, bottom.include=tuning/loop_continuous.yaml, top.c=1, top.kappa_v=1]}
  - {name: cvode-c1-kv4,    group: "continuous beliefs (CVODE), c = 1", set: [time.solver=cvode-bdf, top.include=tuning/loop_continuous.yaml, bottom.include=tuning/loop_continuous.yaml, top.c=1, top.kappa_v=4]}
  - {name: cvode-c1-kv12,   group: "continuous beliefs (CVODE), c = 1", set: [time.solver=cvode-bdf, top.include=tuning/loop_continuous.yaml, bottom.include=tuning/loop_continuous.yaml, top.c=1, top.kappa_v=12]}
  - {name: cvode-c1-kv100,  group: "continuous beliefs (CVODE), c = 1", set: [time.solver=cvode-bdf, top.include=tuning/loop_continuous.yaml, bottom.include=tuning/loop_continuous.yaml, top.c=1, top.kappa_v=100]}
  - {name: cvode-c1-kv1000, group: "continuous beliefs (CVODE), c = 1", set: [time.solver=cvode-bdf, top.include=tuning/loop_continuous.yaml, bottom.include=tuning/loop_continuous.yaml, top.c=1, top.kappa_v=1000]}
  - {name: cvode-c0.1-kv4,    group: "continuous beliefs (CVODE), c = 0.1 and 0.05", set: [time.solver=cvode-bdf, top.include=tuning/loop_continuous.yaml, bottom.include=tuning/loop_continuous.yaml, top.c=0.1, top.kappa_v=4]}
  - {name: cvode-c0.1-kv100,  group: "continuous beliefs (CVODE), c = 0.1 and 0.05", set: [time.solver=cvode-bdf, top.include=tuning/loop_continuous.yaml, bottom.include=tuning/loop_continuous.yaml, top.c=0.1, top.kappa_v=100]}
  - {name: cvode-c0.1-kv1000, group: "continuous beliefs (CVODE), c = 0.1 and 0.05", set: [time.solver=cvode-bdf, top.include=tuning/loop_continuous.yaml, bottom.include=tuning/loop_continuous.yaml, top.c=0.1, top.kappa_v=1000]}
  - {name: cvode-c0.05-kv20,  group: "continuous beliefs (CVODE), c = 0.1 and 0.05", set: [time.solver=cvode-bdf, top.include=tuning/loop_continuous.yaml, bottom.include=tuning/loop_continuous.yaml, top.c=0.05, top.kappa_v=20]}
compare:
  - {title: "causal state mu_v w_L (rad/s)", signals: ["top.mu_v[0]"], range: [-0.5, 1.5]}
  - {title: "causal state mu_v w_R (rad/s)", signals: ["top.mu_v[1]"], range: [-0.5, 4]}
  - {title: "right encoder w_R (rad/s)", signals: ["plant.encoders[1]"], range: [-0.5, 4]}
  - {title: "free energy, top layer", signals: [top.free_energy], range: [0, 100]}
metrics:
  - {name: "mu_v w_L settling 2% [s]", kind: settling_time, signal: "top.mu_v[0]", from: 1.0}
  - {name: "mu_v w_R settling 2% [s]", kind: settling_time, signal: "top.mu_v[1]", from: 1.0}
  - {name: "mu_v w_L at 6 s", kind: mean, signal: "top.mu_v[0]", window: [5.5, 6.0]}
  - {name: "mu_v w_R at 6 s", kind: mean, signal: "top.mu_v[1]", window: [5.5, 6.0]}
  - {name: "w_R settling 2% [s]", kind: settling_time, signal: "plant.encoders[1]", from: 1.0}
  - {name: "omega belief at 6 s", kind: mean, signal: "top.mu_x[2]", window: [5.5, 6.0]}
  - {name: "stable", kind: stable, bound: 1.0e6}
