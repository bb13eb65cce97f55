# Parameters of the solver node, e.g.
#   sph-ros solver --ros-args --params-file config/solver_params.yaml
#   ros2 run sph_ros solver --ros-args --params-file config/solver_params.yaml
# Keyed /** so that they apply whatever the node is called (-r __node:=...) and wherever it runs
# (-r __ns:=/tank1). Rates are per second of simulated time; 0 = the scene's own (sample,
# particles) or every message. real_time_factor and the rates can also change at run time.
/**:
  ros__parameters:
    scene: config/wave_flume_deck_2d.yaml
    overrides: ["time.t_end=10.0"]
    out_dir: runs/solver
    t_end: 0.0                # 0: the scene's time.t_end
    exit_at_end: true         # false: stay up at the end; sph/reset starts a new episode
    real_time_factor: 1.0     # 0: as fast as possible; /diagnostics warns below 90 % of it
    lockstep: false           # true: wait at each sample for a command from every wavemaker's controller
    lockstep_timeout: 1.0     # wall seconds before stepping on with a warning
    include_boundary: false
    rerun_connect: ""         # e.g. rerun+http://127.0.0.1:9876/proxy
    rerun_serve: false
    frames:
      world: world            # parent of the static transform to sph_world
      sph_world: sph_world
      prefix: ""              # e.g. tank1/ for a second solver in the same TF tree
      origin: [0.0, 0.0, 0.0] # sph_world's origin in world (m)
    rates:
      sample: 50.0            # /clock, measurements, control period, log
      particles: 20.0         # sph/particles, /diagnostics
      gauges: 0.0
      probes: 0.0
      pressure: 0.0
      wrenches: 0.0
      joint_states: 0.0
      diagnostics: 2.0
