site_name: reachgrasp
site_description: Workspace-aware online grasp planning
docs_dir: docs
site_dir: site
theme:
  name: mkdocs
strict: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - tables
  - toc:
      permalink: true
nav:
  - Home: index.md
  - Getting started:
      - Python API: python-api.md
      - Glossary: glossary.md
  - Robots:
      - Robots and your own robot: robots.md
      - Setting up a robot: robot-setup.md
      - Base placement: base-placement.md
  - Maps: maps.md
  - Grasp planning:
      - Planning and the selections: planning.md
      - Robust grasp quality: robust-quality.md
  - Scenes: scenes.md
  - Motion and physics:
      - Motion planning, lift tests and picks: motion-physics.md
      - The paper's evaluation: evaluation.md
  - Service: service.md
  - Cold start: cold-start.md
  - Ray: ray.md
  - Viewer: viewer.md
  - Inputs, outputs and caches: inputs.md
  - File formats:
      - Robot, hand, grid, scene, .reach: formats.md
      - grasps.json and run.json: formats-grasps.md
  - Benchmarks: benchmarks.md
