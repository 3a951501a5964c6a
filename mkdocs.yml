site_name: chutedyn
site_description: >-
  Pendulum dynamics of a payload under a cluster of parachutes: the NESC two-parachute
  dumbbell, its linear analysis and pivot point, a multibody simulation, Monte Carlo landing
  dispersions and flight-test identification.
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - navigation.footer
    - search.highlight
    - content.code.copy
    - toc.follow
  palette:
    - scheme: default
      primary: indigo
      toggle:
        icon: material/weather-night
        name: dark mode
    - scheme: slate
      primary: indigo
      toggle:
        icon: material/weather-sunny
        name: light mode

extra_css:
  - stylesheets/extra.css

markdown_extensions:
  - admonition
  - attr_list
  - def_list
  - footnotes
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences

hooks:
  - docs/hooks/crossrefs.py

exclude_docs: |
  hooks/
  figures/

validation:
  omitted_files: warn
  not_found: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

plugins:
  - search
  # the tutorials: jupytext Markdown notebooks, shown as notebooks (tests/package/test_tutorials.py
  # executes them; executing them here would add half a minute to every build)
  - mkdocs-jupyter:
      include: ["tutorials/*.md"]
      execute: true
      include_source: true
  - autorefs
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            extensions:
              - docs/hooks/griffe_exports.py
            heading_level: 2
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: true
            merge_init_into_class: true
            members_order: source
            filters: ["!^_", "^__version__$", "^__call__$"]
            summary:
              attributes: true
              classes: true
              functions: true
              modules: false

nav:
  - Home: index.md
  - User guide:
      - Installing: installing.md
      - The command line: cli.md
      - Scenario files: scenarios.md
      - Model your own vehicle: model-your-own-vehicle.md
      - Studies: studies.md
      - Monte Carlo: montecarlo.md
      - Flight-test identification: identify.md
      - Against flight tests: flight-tests.md
      - The explorer in the browser: explore.md
  - Tutorials:
      - tutorials/index.md
      - Reproduce the paper: tutorials/reproduce-the-paper.md
      - Your own cluster: tutorials/your-own-cluster.md
      - Reconstruct a drop test: tutorials/reconstruct-a-drop-test.md
  - Theory:
      - Model and equation map: model.md
      - Nonlinear dumbbell: dumbbell.md
      - Coupled modes: modes.md
      - The damping budget: damping.md
      - Multibody model: multibody.md
      - Deployment and opening loads: deployment.md
      - Limit cycles: limitcycles.md
      - Two vs three canopies: clusters.md
      - Apparent mass: apparent-mass.md
      - Architecture: architecture.md
  - API reference:
      - api/index.md
      - Package:
          - chutedyn: api/chutedyn.md
      - Foundations:
          - chutedyn.base: api/base/index.md
          - chutedyn.base.background: api/base/background.md
          - chutedyn.base.errors: api/base/errors.md
          - chutedyn.base.exports: api/base/exports.md
          - chutedyn.base.extras: api/base/extras.md
          - chutedyn.base.files: api/base/files.md
          - chutedyn.base.limits: api/base/limits.md
          - chutedyn.base.progress: api/base/progress.md
          - chutedyn.base.results: api/base/results.md
          - chutedyn.base.spawning: api/base/spawning.md
          - chutedyn.base.unit_systems: api/base/unit_systems.md
          - chutedyn.base.units: api/base/units.md
      - Numeric core:
          - chutedyn.core: api/core/index.md
          - chutedyn.core.aero_models: api/core/aero_models.md
          - chutedyn.core.aerodynamics: api/core/aerodynamics.md
          - chutedyn.core.apparent_mass: api/core/apparent_mass.md
          - chutedyn.core.atmosphere: api/core/atmosphere.md
          - chutedyn.core.capsule_aero: api/core/capsule_aero.md
          - chutedyn.core.cluster_aero: api/core/cluster_aero.md
          - chutedyn.core.cluster_contact: api/core/cluster_contact.md
          - chutedyn.core.dumbbell_kernel: api/core/dumbbell_kernel.md
          - chutedyn.core.dumbbell_rhs: api/core/dumbbell_rhs.md
          - chutedyn.core.dynamics: api/core/dynamics.md
          - chutedyn.core.harmonic_balance: api/core/harmonic_balance.md
          - chutedyn.core.jacobian: api/core/jacobian.md
          - chutedyn.core.kinematics: api/core/kinematics.md
          - chutedyn.core.linear: api/core/linear.md
          - chutedyn.core.opening_load: api/core/opening_load.md
          - chutedyn.core.periodic: api/core/periodic.md
          - chutedyn.core.periodogram: api/core/periodogram.md
          - chutedyn.core.pivot: api/core/pivot.md
          - chutedyn.core.quadrature: api/core/quadrature.md
          - chutedyn.core.signals: api/core/signals.md
          - chutedyn.core.turbulence: api/core/turbulence.md
      - Model layer:
          - chutedyn.model: api/model/index.md
          - chutedyn.model.aero_tables: api/model/aero_tables.md
          - chutedyn.model.choices: api/model/choices.md
          - chutedyn.model.config: api/model/config.md
          - chutedyn.model.keys: api/model/keys.md
          - chutedyn.model.options: api/model/options.md
          - chutedyn.model.outputs: api/model/outputs.md
          - chutedyn.model.params: api/model/params.md
          - chutedyn.model.presets: api/model/presets.md
          - chutedyn.model.soundings: api/model/soundings.md
          - chutedyn.model.starts: api/model/starts.md
          - chutedyn.model.us1976_table: api/model/us1976_table.md
      - Linear analysis:
          - chutedyn.linear: api/linear/index.md
          - chutedyn.linear.analysis: api/linear/analysis.md
          - chutedyn.linear.response: api/linear/response.md
          - chutedyn.linear.sinusoid: api/linear/sinusoid.md
      - Simulations:
          - chutedyn.simulation: api/simulation/index.md
          - chutedyn.simulation.dumbbell: api/simulation/dumbbell.md
          - chutedyn.simulation.dumbbell_flow: api/simulation/dumbbell_flow.md
          - chutedyn.simulation.multibody: api/simulation/multibody/index.md
          - chutedyn.simulation.plots: api/simulation/plots.md
          - chutedyn.simulation.simulate: api/simulation/simulate.md
          - chutedyn.simulation.symbolic: api/simulation/symbolic.md
      - Stability:
          - chutedyn.stability: api/stability/index.md
          - chutedyn.stability.choices: api/stability/choices.md
          - chutedyn.stability.damping: api/stability/damping/index.md
          - chutedyn.stability.limitcycle: api/stability/limitcycle/index.md
          - chutedyn.stability.modes: api/stability/modes.md
      - Studies:
          - chutedyn.studies: api/studies/index.md
          - chutedyn.studies.apparent_mass: api/studies/apparent_mass.md
      - Monte Carlo:
          - chutedyn.montecarlo: api/montecarlo/index.md
      - Flight tests:
          - chutedyn.flight: api/flight/index.md
          - chutedyn.flight.choices: api/flight/choices.md
          - chutedyn.flight.comparison: api/flight/comparison/index.md
          - chutedyn.flight.identify: api/flight/identify/index.md
      - Applications:
          - chutedyn.app: api/app/index.md
          - chutedyn.app.choices: api/app/choices.md
          - chutedyn.app.examples: api/app/examples.md
          - chutedyn.app.explorer: api/app/explorer.md
          - chutedyn.app.explorer_model: api/app/explorer_model.md
          - chutedyn.app.reproduce: api/app/reproduce/index.md
