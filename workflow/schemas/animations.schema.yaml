$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Section `animations` of the config: animations of periodic orbits of section `periodic` (one period
  from results/periodic/orbit_trajectories.csv, repeated) -> results/animations/orbit_<case>.<format>:
  the rod on its moving pivot beside the phase-strip trace (nofall.figures.animation); the Ważewski
  survivor beside a fall and the exit maps filling in; the spherical pendulum's cone and located
  survivor in 3-D (nofall.figures.animation_sphere). Units: SI;
  t [s]; fps in frames per second of animation; speed in seconds of motion per second of animation.
type: object
additionalProperties: false
properties:
  cases:
    description: names of cases of section `periodic` whose orbit to animate (each must have found an orbit)
    type: array
    uniqueItems: true
    items: {type: string, pattern: "^[a-z][a-z_]*\\Z"}
    default: [moving]
  formats:
    description: "file formats: gif (Pillow) and/or mp4 (ffmpeg, Debian package ffmpeg)"
    type: array
    minItems: 1
    uniqueItems: true
    items: {enum: [gif, mp4]}
    default: [gif, mp4]
  n_periods: {type: number, exclusiveMinimum: 0, maximum: 20, default: 3, description: "periods of the orbit shown"}
  fps: {type: number, minimum: 1, maximum: 60, default: 15, description: "frames per second of animation"}
  speed: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.0, description: "seconds of motion per second of animation"}
  dpi: {type: number, minimum: 30, maximum: 300, default: 80, description: "resolution [dots per inch] of the 6.4 x 3.2 inch frame"}
  survivor_pair:
    description: >
      The Ważewski survivor of one case of section `wazewski` (results/wazewski/trajectories.csv, to
      the shooting's horizon) beside the start s + delta on its line, which must fall before that
      horizon (one run, nofall.simulate) -> results/animations/survivor_pair.<format>
    type: object
    additionalProperties: false
    default: {}
    properties:
      case: {type: string, pattern: "^[a-z][a-z_]*\\Z", default: moving, description: "a case of section wazewski"}
      delta: {type: number, not: {const: 0}, minimum: -0.5, maximum: 0.5, default: 1.0e-3, description: "offset [rad] of the falling start along the line (s + delta)"}
      fps: {type: number, minimum: 1, maximum: 60, default: 15, description: "frames per second of animation"}
      speed: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.0, description: "seconds of motion per second of animation"}
      dpi: {type: number, minimum: 30, maximum: 300, default: 80, description: "resolution [dots per inch] of the 6.4 x 3.2 inch frame"}
  exit_map:
    description: >
      The exit maps of cases of section `wazewski` (results/wazewski/exit_maps.csv: one run per start
      to the shooting's horizon, its exit time and side) filling in as the horizon T grows: frame k
      shows T_k = horizon (k + 1) / n_frames -> results/animations/exit_map.<format>
    type: object
    additionalProperties: false
    default: {}
    properties:
      cases:
        description: names of cases of section `wazewski`, one panel each
        type: array
        minItems: 1
        maxItems: 4
        uniqueItems: true
        items: {type: string, pattern: "^[a-z][a-z_]*\\Z"}
        default: [held, moving, frictionless]
      n_frames: {type: integer, minimum: 1, maximum: 400, default: 40, description: "frames (horizons T_k)"}
      fps: {type: number, minimum: 1, maximum: 60, default: 8, description: "frames per second of animation"}
      dpi: {type: number, minimum: 30, maximum: 300, default: 80, description: "resolution [dots per inch] of the 6.4 x 2.8 inch frame"}
  sphere_cone:
    description: >
      The steady cone of section sphere.cones under circular forcing (its run started on the cone, over
      sphere.cones.periods periods, from results/sphere/trajectories.csv): the rod on its moving pivot in
      3-D over the horizontal plane -> results/animations/sphere_cone.<format>
    type: object
    additionalProperties: false
    default: {}
    properties:
      fps: {type: number, minimum: 1, maximum: 60, default: 15, description: "frames per second of animation"}
      speed: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.0, description: "seconds of motion per second of animation"}
      trail: {type: number, minimum: 0, maximum: 20, default: 1.0, description: "seconds of motion of the bob's trail"}
      dpi: {type: number, minimum: 30, maximum: 300, default: 80, description: "resolution [dots per inch] of the 4.8 x 4.0 inch frame"}
  sphere_survivor:
    description: >
      The located start of one case of section sphere.wazewski (its summary under
      results/sphere/wazewski/), run again to the subdivision's horizon t1 (one run, the one that gave
      t_direct): the rod on its moving pivot in 3-D -> results/animations/sphere_survivor.<format>
    type: object
    additionalProperties: false
    default: {}
    properties:
      case: {type: string, pattern: "^[a-z][a-z0-9_]*\\Z", default: linear, description: "a case of section sphere.wazewski"}
      fps: {type: number, minimum: 1, maximum: 60, default: 15, description: "frames per second of animation"}
      speed: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.0, description: "seconds of motion per second of animation"}
      trail: {type: number, minimum: 0, maximum: 20, default: 1.0, description: "seconds of motion of the bob's trail"}
      dpi: {type: number, minimum: 30, maximum: 300, default: 80, description: "resolution [dots per inch] of the 4.8 x 4.0 inch frame"}
