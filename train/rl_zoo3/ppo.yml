# rl-zoo3 (2.9.x) hyperparameters for PPO on every registered ShipLanding id (the tiers at the end), in rl-zoo3's keys:
# train/ppo.json's for the paper and sea-state ids, train/ppo_sensors.json's for the Sensors ids
# (tests/test_rl_tooling.py holds them equal). Use with
#   python -m rl_zoo3.train --algo ppo --env ShipLanding-Attitude-v0 --gym-packages shiplanding_env -conf <this file>
# No env_kwargs: each id fixes its world and action mode, so rl-zoo3's training env, its evaluation env
# (which would not get a file's env_kwargs) and enjoy/record_video all get it. The shipped sensor agent was
# also trained with reward_weights {escape_penalty: 30, tilt_penalty: 20}: add
#   --env-kwargs "reward_weights:{'escape_penalty': 30.0, 'tilt_penalty': 20.0}"
# for its reward. The ids with the paper's physical input (N, N m) take these hyperparameters too, though PPO
# learns better in the normalised or attitude action spaces (SB3 warns about an unnormalised action space).
# Differences from shiplanding-train: rl-zoo3 steps a DummyVecEnv of single envs (the same dynamics
# as the native vector env, slower) and evaluates on the mean shaped return, not on the landing metric.
ShipLanding-Attitude-v0: &paper
  n_envs: 8
  n_timesteps: !!float 4e6
  policy: 'MlpPolicy'
  n_steps: 512
  batch_size: 512
  n_epochs: 10
  learning_rate: lin_3e-4
  gamma: 0.999
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  vf_coef: 0.5
  max_grad_norm: 0.5
  normalize: "{'norm_obs': True, 'norm_reward': False}"
  policy_kwargs: "dict(net_arch=[128, 128])"
ShipLanding-v0: *paper
ShipLanding-Normalized-v0: *paper
ShipLanding-SeaState-v0: *paper
ShipLanding-SeaState-Normalized-v0: *paper
ShipLanding-SeaState-Attitude-v0: *paper
ShipLanding-SeaState-Sensors-Attitude-v0: &sensors
  <<: *paper
  n_envs: 16
  n_timesteps: !!float 8e6
  batch_size: 1024
  policy_kwargs: "dict(net_arch=[256, 256])"
ShipLanding-Sensors-v0: *sensors
ShipLanding-Sensors-Attitude-v0: *sensors
ShipLanding-SeaState-Sensors-v0: *sensors
# The benchmark tiers (shiplanding_env.TIERS, docs/benchmark.md): sensor worlds, the sensor agent's hyperparameters.
ShipLanding-Calm-v1: *sensors
ShipLanding-Calm-Normalized-v1: *sensors
ShipLanding-Calm-Attitude-v1: *sensors
ShipLanding-Moderate-v1: *sensors
ShipLanding-Moderate-Normalized-v1: *sensors
ShipLanding-Moderate-Attitude-v1: *sensors
ShipLanding-Rough-v1: *sensors
ShipLanding-Rough-Normalized-v1: *sensors
ShipLanding-Rough-Attitude-v1: *sensors
ShipLanding-Severe-v1: *sensors
ShipLanding-Severe-Normalized-v1: *sensors
ShipLanding-Severe-Attitude-v1: *sensors
