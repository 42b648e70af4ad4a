# exorehab pipeline: the stage graph, the config sections every stage reads, and the profiles.
# `exo-pipeline schema` documents every key; `exo-pipeline validate` checks this file; `make pipeline` runs it.
# A stage appears here only once it is really built (see README.md, "Stages").
seed: 20240607
default_profile: paper

# Stages in run order: cmd (an executable in build/bin), config (sections it reads), inputs ("<stage>/<file>"
# or a committed file), outputs (written into data/runs/<profile>/<stage>/).
stages: {}

model:
  file: data/models/h0914v3.yaml

subjects:
  healthy:
    desc: H0914v3 as published
  patient:
    desc: short hamstrings, optimal fibre length reduced by 20 % (paper; SCONE Tutorial 5b)
    muscles:
      hamstrings: {optimal_fiber_length: 0.8}

profiles:
  paper: {}
  quick: {}
