# Every loss of the registry with its parameters at their defaults (docs/LOSSES.md).
# A training config names one of these (or any loss with other parameters) under `loss:`.
# Keys: name (required), params (optional map; missing keys take the defaults),
# reduction (optional: mean | sum; default mean).
losses:
  - {name: cd_l1}                                   # (mean d_x + mean d_y) / 2
  - {name: cd_l2}                                   # mean d_x^2 + mean d_y^2
  - {name: hyper_cd, params: {alpha: 1}}            # arccosh(1 + alpha d^2), finite gradient at 0
  - {name: hyper_cd_reference, params: {alpha: 1}}  # the public code's clamped arccosh
  - {name: info_cd, params: {tau: 2, lambda: 1.0e-7}}
  - {name: dcd, params: {alpha: 40, lambda: 0.5}}   # density-aware CD (Table III)
  - {name: landau, params: {offset: mode}}          # Landau CD, the paper's form (the default loss)
  - {name: landau_reference}                        # Landau as the public code computes it
  - {name: chi_squared, params: {k: 3, offset: mode}}
  - {name: extreme_value, params: {beta: 1.4, offset: mode}}
  - {name: weibull, params: {k: 2, lambda: 5, offset: mode}}
  - {name: log_logistic, params: {alpha: 5, beta: 2, offset: mode}}
  - {name: gamma, params: {k: 2, theta: 2.5, offset: mode}}   # shape k, scale theta
  - {name: logistic, params: {sigma: 1, offset: mode}}
  - {name: normal, params: {sigma: 1.4, offset: mode}}
