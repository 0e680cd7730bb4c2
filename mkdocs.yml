site_name: capstan_ocp
site_description: Elastic rods, belts and filaments on cylinders - the generalized capstan problem as optimal control
repo_name: capstan_ocp
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  _griffe/
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - The model and its units: model.md
  - Regimes, margins and solvers: regimes.md
  - User guide: guide.md
  - Examples: examples.md
  - Routes over several pulleys: routes.md
  - Where the model stops: limits.md
  - "Is the equilibrium stable?": stability.md
  - The string limit: string_limit.md
  - "Belt drives: the string limit": drives.md
  - Accuracy and speed: accuracy.md
  - Figures: figures_gallery.md
  - API reference: api.md
  - Changelog: changelog.md
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: ["."]
          options:
            docstring_style: numpy
            extensions:
              - docs/_griffe/sphinx_roles.py:SphinxRoles
            show_source: false
            show_root_heading: true
            heading_level: 2
            members_order: source
            merge_init_into_class: true
            show_signature_annotations: false
            separate_signature: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
