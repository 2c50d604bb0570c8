# Loaded into the private namespace of the parameter probe (parameters.test).
t_trav_m: 0.15
f_trav_N: 2          # an int where a float is expected
learning: false
calibration:
  torque_nm: [0.0, 0.17, 0.34]
  force_n: [0.0, 1.05, 2.02]
mispelt_key: 1.0
