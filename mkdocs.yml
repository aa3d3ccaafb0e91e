# The documentation site: `make docs` builds it into site/ (strict: a warning, a broken
# internal link or a notebook cell that fails stops the build). Markdown pages are docs/*.md,
# the API reference is generated from the docstrings (mkdocstrings, numpy style), the
# tutorials are the notebooks of docs/tutorials/, executed at build time.
site_name: plectrum
site_description: Plucked piezoelectric harvesters, the paper's replication and beyond
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - toc.follow
    - content.code.copy
  palette:
    scheme: default
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.details
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
hooks:
  - docs/hooks/claims.py
  - docs/hooks/bench.py
exclude_docs: |
  bench/
  hooks/
  img/*.py
plugins:
  - search
  - mkdocs-jupyter:
      include: ["tutorials/*.ipynb"]
      execute: true
      allow_errors: false
      include_source: false
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: false
            heading_level: 2
nav:
  - Getting started: index.md
  - Tutorials:
      - One pluck, four methods: tutorials/one_pluck_four_methods.ipynb
      - Design a harvester: tutorials/design_a_harvester.ipynb
  - The model:
      - Model, contact law and circuits: architecture.md
      - SI harvesters: physical.md
  - Using it:
      - Command line: cli.md
      - Workflow: workflow.md
      - Configuration: config.md
      - Design studies: design.md
      - Cluster: cluster.md
  - Results:
      - Replication and errata: replication.md
      - Benchmarks: benchmarks.md
  - Development:
      - Testing: testing.md
      - Folder layout: layout.md
  - API reference:
      - plectrum: reference/plectrum.md
      - plectrum.circuits: reference/circuits.md
      - plectrum.physical: reference/physical.md
      - plectrum.design: reference/design.md
      - plectrum.kernels: reference/kernels.md
      - plectrum.presentation: reference/presentation.md
      - plectrum.replication: reference/replication.md
      - plectrum.simulate and friends: reference/simulation.md
