$schema: "https://json-schema.org/draft/2020-12/schema"
title: Q*_RD workflow configuration
description: >
  Configuration of workflows/Snakefile (checked by workflows/config_checks.py and validated
  with snakemake.utils.validate before any job is planned; numbers in YAML 1.2 syntax, all
  finite). SI units throughout: radii in m, speeds in m/s, energies in J/kg, angles in
  degrees, runtime in minutes and memory in MB (Snakemake's resource conventions).
type: object
additionalProperties: false
required: [target_types, radii, resolutions]

$defs:
  type_name:
    type: string
    # a target-type name is a path component and a key of results/qstar.json
    pattern: "^[A-Za-z][A-Za-z0-9_]*$"
    not: {enum: [units, fit, impact, analysis, description, ls2012]}
  positive: {type: number, exclusiveMinimum: 0}
  guess:
    type: object
    additionalProperties: false
    description: first guess of Q*_RD for a radius; the grid spreads around it in log Q_R
    properties:
      law:
        description: >
          ls2012 = Leinhardt & Stewart (2012) Q'*_RD solved self-consistently for the
          projectile at this speed and angle; ba99_<table> = Benz & Asphaug (1999) Q*_D(R_t)
          from reaccumulation.scaling_laws.BENZ_ASPHAUG_1999; fixed = the value Q_R below
        enum: [ls2012, ba99_basalt_3kms, ba99_basalt_5kms, ba99_ice_3kms, ba99_ice_0.5kms, fixed]
      factor: {$ref: "#/$defs/positive", default: 1.0}
      Q_R: {$ref: "#/$defs/positive"}
  rule_resources:
    type: object
    additionalProperties: false
    properties:
      threads: {type: integer, minimum: 1}
      mem_mb: {type: integer, minimum: 1}
      runtime: {type: integer, minimum: 1, description: minutes}
      by_resolution:
        type: array
        description: resource overrides for one resolution (n_target)
        items:
          type: object
          additionalProperties: false
          required: [n_target]
          properties:
            n_target: {type: integer, minimum: 1}
            threads: {type: integer, minimum: 1}
            mem_mb: {type: integer, minimum: 1}
            runtime: {type: integer, minimum: 1}

properties:
  impact:
    type: object
    additionalProperties: false
    default: {}
    properties:
      speed:
        type: number
        exclusiveMinimum: 0
        # 100 km/s is above any impact in the Solar System (a retrograde comet meets the Earth
        # at ~72 km/s); a larger value is a typo (1.0e+9 for 1.0e+3), not a collision study
        exclusiveMaximum: 1.0e+5
        default: 3000.0
        description: "impact speed V_i, m/s (0 < V_i < 100 km/s)"
      angle_deg:
        type: number
        minimum: 0
        exclusiveMaximum: 90
        default: 45.0
        description: impact angle from the surface normal (0 = head-on), degrees

  target_types:
    type: array
    minItems: 1
    uniqueItems: true
    description: >
      built-in types hydro, friction, friction_crushing, friction_crushing_cohesion (Jutzi 2015
      sec. 3.2 targets 1-4), basalt_intact, or a key of custom_target_types
    items: {$ref: "#/$defs/type_name"}

  custom_target_types:
    type: object
    default: {}
    propertyNames: {$ref: "#/$defs/type_name"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [base]
      properties:
        base:
          description: built-in type whose physics switches the run uses (impact.target_type)
          enum: [hydro, friction, friction_crushing, friction_crushing_cohesion, basalt_intact]
        library:
          type: string
          description: material library name, passed as --set materials.target.library=NAME
        overrides:
          type: object
          description: >
            material parameters by name (sph.materials.PARAMETERS, SI), each passed as
            --set materials.target.overrides.NAME=VALUE
          propertyNames: {pattern: "^[A-Za-z_][A-Za-z0-9_]*$"}
          additionalProperties: {type: [number, string, boolean]}
          default: {}
        density:
          $ref: "#/$defs/positive"
          description: bulk density (kg/m^3) used for the first guess only; default the base type's
        first_guess: {$ref: "#/$defs/guess"}

  radii:
    type: array
    minItems: 1
    uniqueItems: true
    description: target radii R_t, m
    items: {$ref: "#/$defs/positive"}

  resolutions:
    type: array
    minItems: 1
    uniqueItems: true
    description: number of target particles (impact.n_target); >= 2 values give a resolution error
    items: {type: integer, minimum: 1}

  energies:
    type: object
    additionalProperties: false
    default: {}
    properties:
      n: {type: integer, minimum: 1, default: 4, description: "energies per (type, radius)"}
      span_dex:
        type: number
        minimum: 0
        default: 1.0
        description: full width in log10 Q_R of the first-pass energies, centred on the first guess
      significant_digits: {type: integer, minimum: 2, maximum: 8, default: 4}

  first_guess:
    type: object
    default: {}
    description: per target type, overrides the built-in first guess (see docs/workflow.md)
    propertyNames: {$ref: "#/$defs/type_name"}
    additionalProperties: {$ref: "#/$defs/guess"}

  extra_energies:
    type: array
    default: []
    description: manual second pass, extra Q_R values (J/kg) for one type and radius
    items:
      type: object
      additionalProperties: false
      required: [target_type, R_t, Q_R]
      properties:
        target_type: {$ref: "#/$defs/type_name"}
        R_t: {$ref: "#/$defs/positive"}
        Q_R: {type: array, minItems: 1, items: {$ref: "#/$defs/positive"}}
        resolutions: {type: array, items: {type: integer, minimum: 1}}

  refine:
    type: object
    additionalProperties: false
    default: {}
    description: automatic second pass (a Snakemake checkpoint) around M_lr/M_tot = 0.5
    properties:
      enabled: {type: boolean, default: false}
      n_new: {type: integer, minimum: 1, default: 2, description: new energies per (type, radius)}

  analysis:
    type: object
    additionalProperties: false
    default: {}
    properties:
      method: {enum: [interpolate, ls2012, logistic], default: interpolate}
      measure:
        enum: [nbody, energy_balance]
        default: nbody
        description: which M_lr/M_tot defines Q*_RD (the other is reported next to it)

  fit:
    type: object
    additionalProperties: false
    default: {}
    description: Benz & Asphaug (1999) form fitted to Q*_RD(R) per target type
    properties:
      radius: {enum: [R_C1, R_t], default: R_C1}
      terms: {enum: [auto, both, gravity, strength], default: auto}

  sph:
    type: object
    additionalProperties: false
    default: {}
    properties:
      scene: {type: string, default: impact, description: "built-in scene name or a path"}
      set:
        type: object
        default: {}
        description: extra --set KEY=VALUE for every sph run (e.g. stop.max_wall_time_s)
        propertyNames: {pattern: "^[A-Za-z_][A-Za-z0-9_.]*$"}
        additionalProperties: {type: [number, string, boolean]}

  handoff:
    type: object
    additionalProperties: false
    default: {}
    properties:
      args: {type: string, default: "", description: extra command-line arguments}

  reaccumulate:
    type: object
    additionalProperties: false
    default: {}
    properties:
      args: {type: string, default: "", description: extra command-line arguments}

  resources:
    type: object
    additionalProperties: false
    default: {}
    description: generic per-rule resources; cluster specifics belong in profiles/
    properties:
      sph: {$ref: "#/$defs/rule_resources"}
      handoff: {$ref: "#/$defs/rule_resources"}
      reaccumulate: {$ref: "#/$defs/rule_resources"}
