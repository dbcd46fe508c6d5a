torso_top: .nan
torso_bottom: .nan
torso_half_width: .inf
head_band: -.inf
run_weight: .NaN
run_quantile: .nan
