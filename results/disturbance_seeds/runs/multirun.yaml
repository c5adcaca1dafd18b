hydra:
  run:
    dir: .
  sweep:
    dir: ${runs_dir}
    subdir: .
  launcher:
    _target_: hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher
    n_jobs: 1
    backend: null
    prefer: processes
    require: null
    verbose: 0
    timeout: null
    pre_dispatch: 2*n_jobs
    batch_size: auto
    temp_folder: null
    max_nbytes: null
    mmap_mode: r
  sweeper:
    _target_: hydra_plugins.towerbench_launcher.sweeper.TowerbenchSweeper
    max_batch_size: null
    params:
      scenario: power_tower_4d8t
      method: stl
      flight: random_dropouts
      flight.replanner.enabled: true,false
      seed: range(0,10)
  help:
    app_name: ${hydra.job.name}
    header: '${hydra.help.app_name} is powered by Hydra.

      '
    footer: 'Powered by Hydra (https://hydra.cc)

      Use --hydra-help to view Hydra specific help

      '
    template: '${hydra.help.header}

      == Configuration groups ==

      Compose your configuration from those groups (group=option)


      $APP_CONFIG_GROUPS


      == Config ==

      Override anything in the config (foo.bar=value)


      $CONFIG


      ${hydra.help.footer}

      '
  hydra_help:
    template: 'Hydra (${hydra.runtime.version})

      See https://hydra.cc for more info.


      == Flags ==

      $FLAGS_HELP


      == Configuration groups ==

      Compose your configuration from those groups (For example, append hydra/job_logging=disabled
      to command line)


      $HYDRA_CONFIG_GROUPS


      Use ''--cfg hydra'' to Show the Hydra config.

      '
    hydra_help: ???
  hydra_logging:
    version: 1
    root: null
    disable_existing_loggers: false
  job_logging:
    version: 1
    formatters:
      simple:
        format: '%(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
    root:
      level: INFO
      handlers:
      - console
    disable_existing_loggers: false
  env: {}
  mode: MULTIRUN
  searchpath: []
  callbacks:
    sweep_progress:
      _target_: towerbench.harness.sweep.SweepProgress
  output_subdir: null
  overrides:
    hydra:
    - hydra/launcher=joblib
    - hydra.launcher.n_jobs=1
    task:
    - experiment=dropout_seeds_4d8t
    - runs_dir=/tmp/towerbench-seeds-vEIa3X/runs
  job:
    name: __main__
    chdir: false
    override_dirname: ''
    id: ???
    num: ???
    config_name: config
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: ','
        exclude_keys:
        - scenario
        - method
        - seed
        - runs_dir
        - experiment
        - force
        - harness.isolate
        - harness.timeout_s
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /tmp/towerbench-seeds-vEIa3X/tree
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: /tmp/towerbench-seeds-vEIa3X/tree/conf
      schema: file
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: ???
    choices:
      experiment: dropout_seeds_4d8t
      flight: none
      method: stl
      scenario: power_tower_2d4t
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: stdout
      hydra/hydra_logging: none
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: towerbench
      hydra/launcher: joblib
      hydra/output: default
  verbose: false
scenario:
  _target_: towerbench.scenarios.build_scenario
  name: power_tower_2d4t
  description: 2 drones, 4 targets around a 20 m observation tower (paper Fig. 3)
  params:
    Ts: 0.05
    T: 60.0
    v_max: 3.0
    a_max: 3.0
    delta_min: 3.0
    c: 5.0
    dwell_s: 1.0
  workspace:
    box:
      lo:
      - 0.0
      - 0.0
      - 0.0
      hi:
      - 14.0
      - 18.0
      - 23.0
  obstacles:
  - name: tower
    prism:
      center:
      - 7.0
      - 9.0
      apothem: 3.0
      sides: 8
      z:
      - 0.0
      - 20.0
  - name: camera
    box:
      lo:
      - 6.0
      - 8.0
      - 20.0
      hi:
      - 8.0
      - 10.0
      - 21.5
  - name: light_w
    box:
      lo:
      - 4.5
      - 8.5
      - 20.0
      hi:
      - 5.5
      - 9.5
      - 20.8
  - name: light_e
    box:
      lo:
      - 8.5
      - 8.5
      - 20.0
      hi:
      - 9.5
      - 9.5
      - 20.8
  - name: mast
    box:
      lo:
      - 3.0
      - 3.5
      - 0.0
      hi:
      - 4.0
      - 4.5
      - 12.0
  - name: shed
    box:
      lo:
      - 9.5
      - 12.5
      - 0.0
      hi:
      - 12.5
      - 14.0
      - 4.0
  allocation: paper
  targets:
  - name: tr1
    box:
      lo:
      - 6.0
      - 3.0
      - 19.5
      hi:
      - 8.0
      - 5.0
      - 21.5
  - name: tr3
    box:
      lo:
      - 1.5
      - 8.0
      - 16.0
      hi:
      - 3.5
      - 10.0
      - 18.0
  - name: tr2
    box:
      lo:
      - 6.0
      - 13.0
      - 19.5
      hi:
      - 8.0
      - 15.0
      - 21.5
  - name: tr4
    box:
      lo:
      - 10.5
      - 8.0
      - 16.0
      hi:
      - 12.5
      - 10.0
      - 18.0
  homes:
  - name: home1
    drone: 1
    start:
    - 2.0
    - 2.0
    - 1.0
    box:
      lo:
      - 1.0
      - 1.0
      - 0.0
      hi:
      - 3.0
      - 3.0
      - 2.0
  - name: home2
    drone: 2
    start:
    - 12.0
    - 16.0
    - 1.0
    box:
      lo:
      - 11.0
      - 15.0
      - 0.0
      hi:
      - 13.0
      - 17.0
      - 2.0
method:
  _target_: towerbench.methods.stl_planner.STLPlanner
  name: stl
  knot_dt: 1.0
  eval_dt: 0.5
  c: null
  min_encoding: epigraph
  fan_in: 16
  hull_splits: 2
  energy_weight: 0.0
  reg_weight: 0.0001
  rest_at_end: true
  cruise_mps: 1.5
  guess_margin_m: 1.0
  guess_jitter_m: 0.5
  max_iter: 1000
  max_wall_time_s: 300.0
  tol: 0.0001
  print_level: 0
  linear_solver: mumps
  mumps_pivot_order: 6
  fallback: true
  lazy: true
  lazy_margin_m: 1.0
  hull_frac: 0.5
  lazy_min_leaves: 64
  lazy_rounds: 5
  last_margin_m: 1.0
  last_hull_frac: null
  polish: true
  skip_at_ceiling: true
  trust_m: 0.5
  trust_moves: 4
  trust_gain_m: 0.005
  exact_margin_m: 0.4
  mu_strategy: adaptive
  mu_max: 0.001
  warm_duals: true
  warm_mu_init: 0.0001
  warm_meets_rows: true
  exact_tol: 1.0e-06
  restarts: 2
  restart_below: 0.95
  restart_early_below: 0.9
  anytime: true
flight:
  name: none
  enabled: false
seed: 0
runs_dir: /tmp/towerbench-seeds-vEIa3X/runs
force: false
harness:
  isolate: true
  timeout_s: 3600.0
