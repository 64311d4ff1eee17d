# The documentation site: `make docs` builds it with warnings as errors (broken links fail).
site_name: wbc-mujoco
site_description: MuJoCo testbed for wave-based control of free-floating spacecraft with flexible appendages
docs_dir: docs
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
    - content.code.copy
  palette:
    - scheme: default

not_in_nav: |
  sweeps/*/summary.md

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

validation:
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    absolute_links: warn
    unrecognized_links: warn
    anchors: warn

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            show_if_no_docstring: false
            filters: ["!^_"]
            heading_level: 2

nav:
  - Home: index.md
  - Getting started: getting_started.md
  - Your own spacecraft: your_spacecraft.md
  - Safe defaults: safe_defaults.md
  - Reference:
      - Scenario files: scenarios.md
      - JSON summary: json_summary.md
      - Errors and exit codes: errors.md
      - Input validation: input_validation.md
  - The paper:
      - The paper's cases and the report: paper_cases.md
      - The model and the controller: model.md
  - Analysis:
      - Stability analysis: stability.md
      - Margins and pointing: margins.md
      - Settling and verdicts: settling_and_verdicts.md
      - Numerics and convergence: numerics.md
  - Plants and hardware:
      - Describing your appendages: appendages.md
      - "Continuous appendages: does the lumped model matter?": continuum.md
      - Actuators and sensors: actuators_sensors.md
      - Six degrees of freedom: six_dof.md
      - Disturbances: disturbances.md
  - Studies:
      - Baselines side by side: compare.md
      - The baselines' designs: baselines.md
      - Sweeps and Monte Carlo: sweeps.md
  - Watching a run: recordings.md
  - Speed:
      - Engines and accuracy: speed.md
      - Benchmarks: benchmarks.md
      - Interactive speed: performance.md
  - Driving from outside:
      - Environments and the socket: environments.md
      - Controller protocol: controller_protocol.md
  - Development:
      - Architecture: architecture.md
      - Combinations: combinations.md
      - Appendage combinations: appendage_combinations.md
      - Layout: layout.md
      - Dependencies: dependencies.md
  - API reference:
      - Overview: reference/index.md
      - Scenarios (config): reference/config.md
      - Plants: reference/plants.md
      - Sensing: reference/sensing.md
      - Controllers: reference/controllers.md
      - Simulation (sim): reference/sim.md
      - Analysis: reference/analysis.md
      - Outputs (sinks): reference/sinks.md
      - Studies: reference/studies.md
      - Environments: reference/envs.md
      - Errors: reference/errors.md
