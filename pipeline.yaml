# exorehab pipeline: the stage graph, the config sections every stage reads, and the profiles.
# `exo-pipeline schema` documents every key; `exo-pipeline validate` checks this file; `make pipeline` runs it.
# A stage appears here only once it is really built (see README.md, "Stages").
seed: 20240607
default_profile: paper

# Stages in run order: cmd (an executable in build/bin), config (sections it reads), inputs ("<stage>/<file>"
# or a committed file), outputs (written into data/runs/<profile>/<stage>/).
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

model:
  file: data/models/h0914v3.yaml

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
  healthy:
    subject: healthy
    duration: 10
    verify_duration: 20
    target_speed: 1.2
    speed_tolerance: 0.05
    min_velocity: 1.0
    threads: 2
    cmaes_evaluations: 600
    cmaes_sigma_factor: 1.5
    ceres_iterations: 2
    relative_step: 0.02

# Recorded reflex gaits (exo-expert).
expert:
  healthy:
    subject: healthy
    episodes: 10
    duration: 20
    rate: 100
    offset_std: 0.005
    require_no_fall: true

profiles:
  paper: {}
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
    expert:
      healthy:
        episodes: 2
        duration: 5
