# The thresholds of the study's +net methods (`dsmt-grasp study` without --param/--params).
# Learnt by `dsmt-grasp calibrate --input frames.csv --out net_params.yaml` on the 360 labelled
# frames of a 90-object study with seed 7 (not the seed 1 the docs report on): the net's default
# thresholds (0.3) fit the paper's template-matching percentages, not these MSAC truths;
# docs/sensing.md section 5.
# before: accuracy 0.9389, hold rate 0.0000
# after:  accuracy 0.9472, hold rate 0.0000
hold: 0.25
t_A: 0.05
t_B: 0.3
t_C: 0.35
