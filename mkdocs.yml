site_name: excavator
site_description: Dynamics of a mini hydraulic excavator's manipulator, verified
docs_dir: docs
theme:
  name: readthedocs
nav:
  - Home: index.md
  - Tutorials:
      - Quick start: guide/quickstart.md
      - Your own machine: guide/own-machine.md
      - Two machines side by side: guide/two-machines.md
      - Your logs: guide/identification.md
  - How-to guides:
      - Your own trajectory: guide/own-trajectory.md
      - Hydraulics and digging forces: guide/hydraulics.md
      - Tipping and lift charts: guide/stability.md
      - Digging: guide/digging.md
      - Closed chains and MuJoCo: guide/closed-chains.md
      - Playback: guide/playback.md
      - The command line: guide/command-line.md
      - The Python API: guide/python-api.md
  - Explanations:
      - The move operation: guide/move-operation.md
      - Three formulations: guide/formulations.md
      - Hydraulic actuation: guide/hydraulic-actuation.md
      - Electric actuation: guide/electric-actuation.md
      - Planning a motion: guide/planning.md
      - Studies and fleets: guide/studies.md
      - Simulation and control: guide/simulation.md
      - Conventions and assumptions: guide/conventions.md
      - How the numbers are checked: checks.md
      - "The house: layers and rooms": explanation/the-house.md
  - Reference:
      - Command line: reference/cli.md
      - The contract: reference/contract.md
      - API: reference/api.md
      - File formats: reference/file-formats.md
      - The parameter file's fields: reference/parameter-fields.md
      - The CSV inputs' columns: reference/csv-columns.md
      - Performance: reference/performance.md
      - Dependencies: reference/dependencies.md
      - Security: security.md
      - Changelog: changelog.md
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - gen-files:
      scripts:
        - docs/gen_cli.py
        - docs/gen_formats.py
  - mkdocstrings:
      handlers:
        python:
          paths: ["."]
          options:
            show_source: false
            docstring_style: sphinx
            show_root_heading: true
            heading_level: 3
exclude_docs: |
  gen_cli.py
  gen_formats.py
  scripts/
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
