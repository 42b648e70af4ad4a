# exorehab pipeline: the stage graph, the config sections every stage reads, and the profiles.
# `exo-pipeline schema` documents every key; `exo-pipeline validate` checks this file; `make pipeline` runs it.
# A stage appears here only once it is really built (see README.md, "Stages").
seed: 20240607
default_profile: paper

# Stages in run order: cmd (one of the stage executables the build lists in build/bin/exo-stages.list), config
# (sections it reads), inputs ("<stage>/<file>" or a committed file), outputs (written into
# data/runs/<profile>/<stage>/).
stages:
  tune_healthy:
    cmd: exo-tune
    desc: GH2010 reflex gains of the healthy subject at 1.2 m/s (CMA-ES seed + Ceres), verified by a long walk
    config: [model, subjects, controller, tuning.healthy]
    outputs: [gains.par, tuning.h5]
  expert:
    cmd: exo-expert
    desc: the healthy expert gait, N episodes at 100 Hz (DESIGN.md trajectory layout) + .sto + gains
    config: [model, subjects, controller, expert.healthy]
    inputs: [tune_healthy/gains.par]
    outputs: [expert.h5, expert.sto, gains.par]
  tune_patient:
    cmd: exo-tune
    desc: GH2010 gains of the patient (hamstring l_opt × 0.8), warm-started from the healthy gains (Tutorial 5b objective)
    config: [model, subjects, controller, tuning.patient]
    inputs: [tune_healthy/gains.par]
    outputs: [gains.par, tuning.h5]
  patient:
    cmd: exo-expert
    desc: the patient's reflex gait without exoskeleton, N episodes at 100 Hz + .sto + gains
    config: [model, subjects, controller, expert.patient]
    inputs: [tune_patient/gains.par]
    outputs: [patient.h5, patient.sto, gains.par]
  sweep:
    cmd: exo-sweep
    desc: the reward-weight search — every point × training seed trained, validated on its own seeds, compared; MPI ranks
    config: [model, subjects, controller, training, evaluation, metrics, sweep]
    inputs: [tune_healthy/gains.par, tune_patient/gains.par, expert/expert.h5]
    outputs: [sweep.h5, sweep.json, selected.json]
  train:
    cmd: exo-train
    desc: GAIL + PPO exo policy on the patient (src/env), resumable from its checkpoints; policy + SB3-style log.csv
    config: [model, subjects, controller, training]
    inputs: [tune_patient/gains.par, expert/expert.h5, sweep/selected.json]
    outputs: [policy.ckpt, log.csv, snapshots.ckpt]
    publish: [policy.ckpt, log.csv, snapshots.ckpt]  # beside the report; `exo-pipeline restore` puts them back
  tune_pd:
    cmd: exo-tune-pd
    desc: the non-learning baseline pd_tracking — PD gains tracking the healthy gait cycle, CMA-ES on validation seeds
    config: [model, subjects, controller, training.env, evaluation, metrics, pd_tracking]
    inputs: [tune_healthy/gains.par, tune_patient/gains.par, expert/expert.h5]
    outputs: [pd_tracking.h5]
  evaluate:
    cmd: exo-evaluate
    desc: 10 rollouts each of healthy, pathological, corrected (policy mean action) and pd_tracking, same seeds → rollouts.h5
    config: [model, subjects, controller, training.env, evaluation]
    inputs: [tune_healthy/gains.par, tune_patient/gains.par, train/policy.ckpt, tune_pd/pd_tracking.h5]
    outputs: [rollouts.h5]
  robustness:
    cmd: exo-robustness
    desc: walks the policy never trained on — 30 s, 4× start offsets, ±10 % BW pushes — falls, per-block Table 1, recovery
    config: [model, subjects, controller, training.env, evaluation, metrics]
    inputs: [tune_healthy/gains.par, tune_patient/gains.par, train/policy.ckpt, tune_pd/pd_tracking.h5]
    outputs: [robustness.h5, robustness.json]
  metrics:
    cmd: exo-metrics
    desc: MSE, MAE and dissimilarity of every condition vs healthy (time, gait-cycle, DTW) + gait measures
    config: [model, metrics]
    inputs: [evaluate/rollouts.h5]
    outputs: [metrics.h5, metrics.json]
  render:
    cmd: exo-render
    desc: Figure 1 (OSMesa filmstrips), Figure 2 (joint angles over the gait cycle), training curves, the sweep's ranking
    config: [model, render]
    inputs: [evaluate/rollouts.h5, train/log.csv, sweep/sweep.json]
    outputs: [figure1.png, figure2.png, figure2.svg, training_curves.png, training_curves.svg, sweep.png, sweep.svg]
  report:
    cmd: exo-report
    desc: reports/<profile>/{index.html, report.md, report.h5, metrics.json} with Table 1 beside the paper
    config: [report, model, training]  # model and training: the Limitations section's degrees of freedom and departures
    inputs: [metrics/metrics.json, render/figure1.png, render/figure2.png, render/training_curves.png, render/sweep.png,
             sweep/sweep.json, train/log.csv, robustness/robustness.json]
    outputs: [index.html, report.md, report.h5, metrics.json]

model:
  file: data/models/h0914v3.yaml
  # Every stage integrates with this scheme (the default; docs/performance.md). The committed gains are tuned under it:
  # change it, retune (semi_explicit_euler2, symplectic_euler ... stay selectable).
  simulation: {integrator: semi_implicit_euler, fixed_step: 0.001}

subjects:
  healthy:
    desc: H0914v3 as published
  patient:
    desc: short hamstrings, optimal fibre length reduced by 20 % (paper; SCONE Tutorial 5b)
    muscles:
      hamstrings: {optimal_fiber_length: 0.8}

# The reflex controller (SCONE ControllerGH2010v12) and where every gait episode starts.
controller:
  params: data/params/gh2010_init.par
  initial_state: InitStateH0918Gait10ActA

# Reflex-gain tuning per subject (exo-tune). Objective: SCONE MeasureGait10Grf15 (healthy) / Tutorial 5b's
# MeasureGait05 (patient) + 100·(v − target)²; published only if the verification walk does not fall.
tuning:
  # Robust tuning: every candidate is scored over its start and 5 starts perturbed by 7.5 mrad (more than
  # the 5 mrad the expert and evaluation stages draw, on other seeds), 20 s each; the verification walks all six.
  healthy:
    subject: healthy
    duration: 20
    episodes: 6
    offset_std: 0.0075
    verify_duration: 20
    target_speed: 1.2
    speed_tolerance: 0.05
    min_velocity: 1.0
    threads: 2
    cmaes_evaluations: 600
    cmaes_sigma_factor: 1.5
    ceres_iterations: 0     # how healthy_tuned.par was made (CMA-ES only); > 0 adds the Ceres solve
    relative_step: 0.02
  # Warm start from the healthy gains (the stage's input); `reuse: true` publishes them unchanged if they walk.
  patient:
    subject: patient
    duration: 20
    episodes: 6
    offset_std: 0.0075
    verify_duration: 20
    target_speed: 0
    min_velocity: 0.5
    threads: 2
    cmaes_evaluations: 700
    cmaes_sigma_factor: 3
    ceres_iterations: 0

# Recorded reflex gaits (exo-expert).
expert:
  healthy:
    subject: healthy
    episodes: 10
    duration: 20
    rate: 100
    offset_std: 0.005
    require_no_fall: true
  # The same 10 × 20 s at 5 mrad as the healthy gait (the patient's gains are tuned over perturbed starts).
  patient:
    subject: patient
    episodes: 10
    duration: 20
    rate: 100
    offset_std: 0.005
    require_no_fall: true

# GAIL + PPO on the exoskeleton environment (exo-train; `exo-pipeline schema` documents every key).
training:
  subject: patient
  gains: tune_patient/gains.par
  expert: expert/expert.h5
  reward: gail                                             # the paper's Table 1; sweep_best: the sweep's selection
  selection: sweep/selected.json                           # read only when reward is sweep_best
  reward_configs:
    gail: {disc: 10}                                       # the paper's Table 1: discriminator only
    gail_task: {velocity: 10, grf: -3, limit: -0.1, disc: 10}
    task_only: {velocity: 10, grf: -3, limit: -0.1}       # the control: the paper's task terms, no discriminator
  envs: 8
  env_threads: 0
  checkpoint_every: 10
  env:
    policy_period: 0.01
    episode_duration: 10
    action_scale: 50
    offset_std: 0.005
    torso_min_height: 0.9
    target_velocity: 1.2
    grf_threshold: 1.2
  trainer:
    total_steps: 30000000
    normalize_observations: true
    policy: {actor_hidden: [512, 512], critic_hidden: [512, 512], activation: tanh, initial_std: 0.5}
    # The paper gives the networks, the learning rate and the minibatch; rollout length and epochs are ours: 1024 steps ×
    # 8 envs, 5 epochs, the settings of every medium-budget result (docs/training.md), at half the update cost of SB3's
    # 2048 × 10 (docs/paper-run.md).
    ppo: {learning_rate: 0.0003, n_steps: 1024, n_epochs: 5, minibatch_size: 512, gamma: 0.99, gae_lambda: 0.95,
          clip_range: 0.2, ent_coef: 0, vf_coef: 0.5, max_grad_norm: 0.5}
    gail:
      enabled: true
      loop_order: discriminator_first
      warmup_iterations: 10
      warmup_updates: 20
      discriminator: {hidden: [64, 64], penalty: wgan_gp, penalty_weight: 10, learning_rate: 0.0001, batch_size: 256,
                      updates_per_iteration: 5}
    # Kept because it helps (measured: gail_task at the medium budget, 3 training seeds, docs/training.md): corrected falls 4/30 → 0/30, time-aligned MSE 1.17 → 0.73 (pathological 0.93). seeds_raw: without.
    normalize_rewards: true

# The paper's comparison (exo-evaluate): the same seeds for every condition.
evaluation:
  episodes: 10
  duration: 10
  healthy_subject: healthy
  healthy_gains: tune_healthy/gains.par
  patient_subject: patient
  patient_gains: tune_patient/gains.par
  policy: train/policy.ckpt
  pd_tracking: tune_pd/pd_tracking.h5
  # walks the policy never trained on (exo-robustness; study/robustness.h): 30 s, 4× the start offsets, ±10 % body
  # weight pushes on the torso for 0.2 s at a seeded time in [3, 7] s
  robustness: {episodes: 10, long_duration: 30, block: 10, offset_scale: 4, push_fraction: 0.1, push_duration: 0.2,
               push_earliest: 3, push_latest: 7}

# The non-learning baseline (exo-tune-pd; study/pd_tuning.h, docs/metrics.md "pd_tracking"): the exo's four motors
# track the healthy mean gait cycle (expert data) with PD torques, each leg's phase from the patient's own heel
# strikes, ±50 N·m; the four gains (hip, knee) tuned by CMA-ES for Table 1's dissimilarity on validation seeds.
pd_tracking:
  expert: expert/expert.h5
  episodes: 4
  max_evaluations: 240

# The paper's reward-weight search (exo-sweep; study/sweep.h, docs/sweep.md). Every point × training seed is one
# job: trained at `total_steps`, evaluated on *validation* seeds drawn from the sweep stage's own seed (never the
# evaluate stage's reported seeds), compared as the metrics stage does (falls held to the window); the lowest mean
# validation dissimilarity (time alignment: Table 1's) is selected into selected.json (training.reward: sweep_best).
# Off in the paper profile: 15 points × 3e7 steps is weeks on 2 cores (profiles sweep_medium, sweep_cluster).
sweep:
  enabled: false
  # grid (the default): velocity [0, 10], grf [0, -3], limit [0, -0.1], disc [0, 10], less the all-zero point
  seeds: [1]
  total_steps: 500000
  validation: {episodes: 10}
  alignment: time
  checkpoint_every: 5
  launcher: {ranks: 1}   # ranks > 1: exo-pipeline runs the stage under mpirun (README, "Sweeps over MPI")

# Comparison with the healthy reference (exo-metrics; definitions in docs/metrics.md).
metrics:
  skip_initial: 2
  table_alignment: time
  grf_normalisation: body_weight
  dtw_band: 0.1

# Figures (exo-render).
render:
  skip_initial: 2
  frames: 8

report:
  title: "exorehab: Active Gait Rehabilitation using Inverse Reinforcement Learning, reproduced"

profiles:
  # The published reproduction (reports/paper/, README "Results"; docs/paper-run.md): `make pipeline`. The reflex gains
  # start from the committed tuned ones and are published unchanged when they walk (the `retune` profile remakes them).
  # A campaign (pipeline/campaign.h): every configuration × its training seeds at the paper's budget, each run
  # published into reports/paper/seeds/<configuration>/seed-<N>/ as it ends, the summary over seeds in
  # reports/paper/study.md. `exo-pipeline status` shows where it stands; `make pipeline` continues it.
  paper:
    tuning:
      healthy: {start: data/params/healthy_tuned.par, reuse: true}
      patient: {start: data/params/patient_tuned.par, reuse: true}
    training:
      snapshot_steps: [10000000, 20000000]    # the policy at 1e7 and 2e7 steps too: each seed's budget curve
    study:
      configurations:
        gail: {set: {training.reward: gail}, seeds: [1, 2, 3, 4, 5]}             # the paper's Table 1
        task_only: {set: {training.reward: task_only}, seeds: [1, 2, 3]}         # the control
        gail_task: {set: {training.reward: gail_task}, seeds: [1, 2, 3]}         # the paper's best weights
  # How data/params/{healthy,patient}_tuned.par were made: both subjects retuned under the default scheme
  # from the previous committed gains with the robust objective above (`exo-pipeline run --profile retune --until
  # tune_patient`, then copy data/runs/retune/tune_*/gains.par).
  retune:
    tuning:
      healthy: {start: data/params/healthy_tuned.par, cmaes_evaluations: 400, cmaes_sigma_factor: 1.0}
      patient: {start: data/params/patient_tuned.par, cmaes_evaluations: 500, cmaes_sigma_factor: 1.5}
  # Documented medium run: 2e6 steps with the paper's networks, from the committed tuned gains (healthy and
  # patient, both reused when they walk).
  # `exo-pipeline run --profile medium` (the train stage resumes from data/runs/medium/train/work/ if interrupted).
  medium:
    tuning:
      healthy:
        start: data/params/healthy_tuned.par
        reuse: true
      patient:
        start: data/params/patient_tuned.par
        reuse: true
    training:
      reward: gail_task
      checkpoint_every: 5
      trainer:
        total_steps: 2000000
        ppo: {n_steps: 1024, n_epochs: 5, minibatch_size: 512}
  # CI: start from the committed tuned gains with tiny budgets (a few minutes on 2 cores).
  quick:
    tuning:
      healthy:
        start: data/params/healthy_tuned.par
        duration: 4
        verify_duration: 10
        cmaes_evaluations: 0
        ceres_iterations: 1
        free: [S00111.soleus.KF, S00011.vasti.KF, stance_load_threshold]
      patient:
        start: data/params/patient_tuned.par
        reuse: true
    # a tiny sweep (task-only, discriminator-only, the paper's best) whose selection the train stage uses
    sweep:
      enabled: true
      points:
        task: {velocity: 10, grf: -3, limit: -0.1}
        disc: {disc: 10}
        paper: {velocity: 10, grf: -3, limit: -0.1, disc: 10}
      total_steps: 1024
      checkpoint_every: 0
      validation: {episodes: 2, duration: 2}
    training:
      reward: sweep_best
      envs: 4
      checkpoint_every: 2
      trainer:
        total_steps: 4096
        policy: {actor_hidden: [64, 64], critic_hidden: [64, 64]}
        ppo: {n_steps: 256, n_epochs: 4, minibatch_size: 256}
        gail: {warmup_iterations: 1, warmup_updates: 5}
    evaluation:
      episodes: 2
      duration: 4
      robustness: {episodes: 1, long_duration: 6, block: 3, push_earliest: 2, push_latest: 2.5, recovery_pre_window: 1}
    pd_tracking: {episodes: 2, max_evaluations: 16}
    metrics: {skip_initial: 0.5}
    render: {skip_initial: 0.5}
  # Which PPO settings to train the campaign with (docs/training.md): the paper profile's 1024 steps × 8 envs and 5
  # epochs against SB3's 2048 × 10, gail, 3 training seeds each, at equal env steps (2e6, the medium budget) and at
  # equal wall time (1024 × 5 for 3e6 steps: SB3's settings cost about 1.5× per step): `exo-pipeline run --profile
  # ppo_settings` (reports/ppo_settings/study.md).
  ppo_settings:
    tuning:
      healthy: {start: data/params/healthy_tuned.par, reuse: true}
      patient: {start: data/params/patient_tuned.par, reuse: true}
    training:
      reward: gail
      checkpoint_every: 5
      trainer: {total_steps: 2000000}
    # the study compares PPO settings (corrected against pathological): no pd_tracking baseline and no robustness
    # walks, which its published runs predate (issue 26); the paper and medium profiles have both
    evaluation: {pd_tracking: "", robustness: {enabled: false}}
    study:
      configurations:
        n1024_e5: {set: {training.trainer.ppo.n_steps: 1024, training.trainer.ppo.n_epochs: 5}, seeds: [1, 2, 3]}
        n2048_e10: {set: {training.trainer.ppo.n_steps: 2048, training.trainer.ppo.n_epochs: 10}, seeds: [1, 2, 3]}
        n1024_e5_3e6:
          set: {training.trainer.ppo.n_steps: 1024, training.trainer.ppo.n_epochs: 5, training.trainer.total_steps: 3000000}
          seeds: [1, 2, 3]
  # The campaign machinery at CI size (a minute on 2 cores; tests/stages/campaign_test.cpp): two configurations, three
  # runs, tiny networks and budgets, snapshots at 512 and 1024 steps. `exo-pipeline run --profile quick_campaign`.
  quick_campaign:
    tuning:
      healthy: {start: data/params/healthy_tuned.par, reuse: true, episodes: 1, verify_duration: 10}
      patient: {start: data/params/patient_tuned.par, reuse: true, episodes: 1, verify_duration: 10}
    expert:
      healthy: {episodes: 2, duration: 4}
      patient: {episodes: 2, duration: 4}
    training:
      envs: 2
      snapshot_steps: [512, 1024]
      trainer:
        total_steps: 2048
        policy: {actor_hidden: [16, 16], critic_hidden: [16, 16]}
        ppo: {n_steps: 256, n_epochs: 2, minibatch_size: 256}
        gail: {warmup_iterations: 1, warmup_updates: 2}
    evaluation:
      episodes: 2
      duration: 4
      robustness: {episodes: 1, long_duration: 6, block: 3, push_earliest: 2, push_latest: 2.5, recovery_pre_window: 1}
    pd_tracking: {episodes: 1, max_evaluations: 8}
    metrics:
      skip_initial: 0.5
    render:
      skip_initial: 0.5
    study:
      configurations:
        gail: {set: {training.reward: gail}, seeds: [1, 2]}
        task_only: {set: {training.reward: task_only}, seeds: [1]}
  # The paper's Table 1 configuration (gail: discriminator only) and the paper's best weights (gail_task),
  # 3 training seeds each at the medium budget, every run evaluated on the same evaluation seeds; one command:
  # `exo-pipeline run --profile seeds` (each variant in data/runs/seeds/variants/<variant>/; the summary over seeds
  # in reports/seeds/study.md). Resumes where it stopped.
  seeds:
    tuning:
      healthy: {start: data/params/healthy_tuned.par, reuse: true}
      patient: {start: data/params/patient_tuned.par, reuse: true}
    training:
      checkpoint_every: 5
      trainer:
        total_steps: 2000000
        ppo: {n_steps: 1024, n_epochs: 5, minibatch_size: 512}
    study:
      grid:
        training.reward: [gail, gail_task]
        training.seed: [1, 2, 3]
  # Measured: one global gradient clip (SB3, the paper: the default) against the actor's and the
  # critic's gradients clipped separately and against return normalisation (SB3 norm_reward), 2 × 2, gail_task,
  # training seed 1 at the seeds profile's medium budget: `exo-pipeline run --profile ablation`
  # (reports/ablation/study.md; results in docs/training.md).
  ablation:
    tuning:
      healthy: {start: data/params/healthy_tuned.par, reuse: true}
      patient: {start: data/params/patient_tuned.par, reuse: true}
    training:
      reward: gail_task
      seed: 1
      checkpoint_every: 5
      trainer:
        total_steps: 2000000
        ppo: {n_steps: 1024, n_epochs: 5, minibatch_size: 512}
    study:
      grid:
        training.trainer.ppo.clip_per_network: [false, true]
        training.trainer.normalize_rewards: [false, true]
      seed_key: training.seed
  # The medium sweep (docs/sweep.md): the default 15-point grid, training seed 1, 5e5 steps per point with the medium
  # run's PPO settings, 2 ranks on the 2-core VM; then the final policy with the selected weights at the medium
  # budget (training seed 1, not a sweep job), evaluated on the reported seeds: `exo-pipeline run --profile sweep_medium`.
  sweep_medium:
    tuning:
      healthy: {start: data/params/healthy_tuned.par, reuse: true}
      patient: {start: data/params/patient_tuned.par, reuse: true}
    sweep:
      enabled: true
      launcher: {ranks: 2}
    training:
      reward: sweep_best
      seed: 1
      checkpoint_every: 5
      trainer:
        total_steps: 2000000
        ppo: {n_steps: 1024, n_epochs: 5, minibatch_size: 512}
  # The paper-scale sweep for a cluster: 15 points × 3 training seeds × 3e7 steps (45 jobs, one rank each; weeks on
  # one 2-core machine). Give the machines: `exo-pipeline run --profile sweep_cluster --set
  # sweep.launcher.hostfile=hosts` (README, "Sweeps over MPI"); the run folder must be on a shared file system.
  sweep_cluster:
    sweep:
      enabled: true
      seeds: [1, 2, 3]
      total_steps: 30000000
      checkpoint_every: 10
      launcher: {ranks: 45, oversubscribe: false}   # mpirun refuses unless the hostfile or allocation has 45 slots
    training:
      reward: sweep_best
  # The seeds study as first measured, before return normalisation became the default (docs/training.md): `exo-pipeline run --profile seeds_raw` (reports/seeds_raw/study.md).
  seeds_raw:
    tuning:
      healthy: {start: data/params/healthy_tuned.par, reuse: true}
      patient: {start: data/params/patient_tuned.par, reuse: true}
    training:
      checkpoint_every: 5
      trainer:
        total_steps: 2000000
        normalize_rewards: false
        ppo: {n_steps: 1024, n_epochs: 5, minibatch_size: 512}
    study:
      grid:
        training.reward: [gail, gail_task]
        training.seed: [1, 2, 3]
