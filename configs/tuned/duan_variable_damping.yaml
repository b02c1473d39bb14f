controller: duan_variable_damping
gains:
  m_kg: 0.1842786429244981
  b_n_s_per_m: 279.88999002545
  sigma: 0.005163872714249057
  eps_m_per_s: 0.02218485690868242
  discretization: zoh
objective: IQM score (fti.score v1) over 16 draws from random/train (rng seed 42),
  env seed 0
score_iqm:
  iqm: 88.50244193357062
  ci_low: 85.04158374986523
  ci_high: 90.79802478935952
  n: 16
default_preset_score_iqm:
  iqm: 86.64666342010968
  ci_low: 82.72880766130082
  ci_high: 89.4187421538063
  n: 16
n_evaluated: 65
search_space:
  m_kg:
  - 0.01
  - 10.0
  - log
  b_n_s_per_m:
  - 50.0
  - 10000.0
  - log
  sigma:
  - 0.0
  - 0.5
  - linear
  eps_m_per_s:
  - 1.0e-06
  - 0.1
  - log
generated_by: fti tune duan_variable_damping --n-scenarios 16 --n-candidates 40 --refine-rounds
  2 --n-refine 12 --seed 42
