# The documentation site: `mkdocs serve` (pip install '.[docs]') shows it at
# http://127.0.0.1:8000; tests/test_site.py builds it with warnings as errors.
site_name: epiplan and del_core
site_description: Dynamic epistemic logic (del_core) and epistemic multi-robot planning (epiplan)
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.suggest

# Made at build time: the API and CLI references, pictures of models, copies of linked files.
hooks:
  - tools/site_hooks.py

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
  not_found: warn

plugins:
  - search
  - autorefs
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            extensions:
              - tools/sitegen/docstrings.py:MarkdownDocstrings
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: true
            members_order: source
            filters: public
            show_submodules: false
            heading_level: 2
            show_if_no_docstring: true

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.superfences

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The logic:
      - The language: language.md
      - Formulas: formulas.md
      - Models: models.md
      - Symbolic backend: symbolic.md
      - Classic examples: examples.md
      - DEL tutorial: tutorial.md
      - Epistemic planning: planning.md
  - Command lines:
      - Guide: cli.md
      - Reference: cli-reference.md
  - The planner:
      - The paper, executable: paper.md
      - Epistemic layer: epistemic.md
      - Planner and simulator: planner.md
      - Embedding the planner: embedding.md
      - Geometry: geometry.md
      - Results: results.md
  - Verification:
      - Property-based verification: property-testing.md
      - Consensus strategies: verify.md
  - Performance: performance.md
  - API reference:
      - del_core: api/del_core.md
      - del_core.syntax: api/del_core.syntax.md
      - del_core.models: api/del_core.models.md
      - del_core.semantics: api/del_core.semantics.md
      - del_core.io: api/del_core.io.md
      - del_core.symbolic: api/del_core.symbolic.md
      - del_core.planning: api/del_core.planning.md
      - del_core.mastar: api/del_core.mastar.md
      - del_core.cli: api/del_core.cli.md
      - del_core.examples: api/del_core.examples.md
      - del_core.testing: api/del_core.testing.md
      - epiplan: api/epiplan.md
      - epiplan.epistemic: api/epiplan.epistemic.md
      - epiplan.geometry: api/epiplan.geometry.md
      - epiplan.planner: api/epiplan.planner.md
      - epiplan.sim: api/epiplan.sim.md
      - epiplan.missions: api/epiplan.missions.md
      - epiplan.irsim_bridge: api/epiplan.irsim_bridge.md
