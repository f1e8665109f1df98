# Written by `lidar_completion distill` (loss distillation, paper Alg. 1)
reference:
  name: hyper_cd
  params:
    alpha: 1
grid:
  d_min: 0
  d_max: 0.01
  points: 51
  distribution: runs/seeds512_cd_l1_seed1/histogram.csv
method: exact
loss:
  name: weibull
  params:
    k: 1.7000000000000002
    lambda: 4.5
    offset: mode
ranking:
  - rank: 1
    objective: 4.7844700971659197e-09
    candidates: 1560
    loss:
      name: weibull
      params:
        k: 1.7000000000000002
        lambda: 4.5
        offset: mode
  - rank: 2
    objective: 5.0013566861192641e-09
    candidates: 99
    loss:
      name: normal
      params:
        sigma: 2.4500000000000002
        offset: mode
  - rank: 3
    objective: 2.3205559572564995e-08
    candidates: 99
    loss:
      name: extreme_value
      params:
        beta: 2.4500000000000002
        offset: mode
  - rank: 4
    objective: 2.8869968885097909e-08
    candidates: 1560
    loss:
      name: log_logistic
      params:
        alpha: 8.25
        beta: 4.4000000000000004
        offset: mode
  - rank: 5
    objective: 2.9445236807656456e-08
    candidates: 91
    loss:
      name: chi_squared
      params:
        k: 5
        offset: mode
  - rank: 6
    objective: 2.9445236807656456e-08
    candidates: 1640
    loss:
      name: gamma
      params:
        k: 2.5
        theta: 2
        offset: mode
  - rank: 7
    objective: 2.5733051773217529e-07
    candidates: 99
    loss:
      name: logistic
      params:
        sigma: 1.7500000000000002
        offset: mode
  - rank: 8
    objective: 2.5107946202223783e-05
    candidates: 1
    loss:
      name: landau
      params:
        offset: mode
