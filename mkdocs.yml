# The docs site: `make docs` builds it into site/ (mkdocs build --strict), `.venv/bin/mkdocs serve` serves it.
# The pages include the README's sections (pymdownx.snippets, between its --8<-- markers), so the
# README stays the one source; the reference is built from the docstrings (mkdocstrings).
site_name: towerbench
site_description: STL trajectory planning for fleets of inspection drones, and a benchmark around it
repo_url: ""
docs_dir: docs
site_dir: site
strict: true
nav:
  - Getting started: index.md
  - Concepts: concepts.md
  - Methods: methods.md
  - The harness: harness.md
  - Results: results.md
  - Python API: api.md
  - Reference: reference.md
theme:
  name: mkdocs
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: google
            show_source: false
            show_root_heading: false
            heading_level: 3
validation:
  links:
    not_found: warn
    anchors: info
