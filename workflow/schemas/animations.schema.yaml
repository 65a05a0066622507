$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Section `animations` of the config: animations of periodic orbits of section `periodic` (one period
  from results/periodic/orbit_trajectories.csv, repeated) -> results/animations/orbit_<case>.<format>:
  the rod on its moving pivot beside the phase-strip trace (nofall.figures.animation). Units: SI;
  t [s]; fps in frames per second of animation; speed in seconds of motion per second of animation.
type: object
additionalProperties: false
properties:
  cases:
    description: names of cases of section `periodic` whose orbit to animate (each must have found an orbit)
    type: array
    uniqueItems: true
    items: {type: string, pattern: "^[a-z][a-z_]*$"}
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
