# The documentation site: `make docs` builds it into build/site with `mkdocs build --strict`
# (a warning, a broken link or anchor, or a missing reference fails the build).
# docs/README.md says how it is put together and why mkdocs.
site_name: glshade
site_description: Headless OpenGL Gouraud / Phong renderer cross-checked against a float64 NumPy reference
docs_dir: docs
site_dir: build/site
strict: true
use_directory_urls: false   # the built site opens from file:// as well as from a server

exclude_docs: |
  README.md
  bench/README-section.md
  brdf/README-section.md

theme:
  name: material
  font: false      # no web fonts fetched by the pages
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.suggest

hooks:
  - scripts/docsite/hooks.py

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

markdown_extensions:
  - tables
  - attr_list
  - admonition
  - toc:
      permalink: true
  - pymdownx.superfences:
      custom_fences:
        - name: mermaid
          class: mermaid
          format: !!python/name:pymdownx.superfences.fence_code_format
  - pymdownx.highlight
  # the tutorials show their scripts' own sections (--8<-- "tutorials/x.py:name"), so the page
  # is the script that make test runs
  - pymdownx.snippets:
      base_path: [docs]
      check_paths: true
      dedent_subsections: true

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            # Converted(default, convert) fields show their default (scripts/docsite)
            extensions:
              - scripts/docsite/griffe_converted.py:ConvertedDefaults
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            heading_level: 2
            filters: ["!^_"]
            show_if_no_docstring: false
            merge_init_into_class: true
            separate_signature: true
            show_signature_annotations: false

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - Gouraud vs Phong on your own mesh: tutorials/gouraud-vs-phong-report.md
      - Pixel-diff tests in CI: tutorials/pixel-diff-ci.md
      - BRDFs from micro-geometry and MERL files: tutorials/brdfs.md
      - A dataset on a Dask cluster: tutorials/dask-dataset.md
  - How-to and reference:
      - Command line: command-line.md
      - Command-line reference: reference/cli.md
      - Scene files: scene-files.md
      - Scene-file keys: reference/scene-keys.md
      - Batch rendering and the manifest: batch.md
      - Pixel-diff tests (pytest plugin): pytest-plugin.md
      - pytest plugin options: reference/pytest-options.md
      - Snapshots in depth: snapshots.md
      - Python API tour: python-api.md
      - API and CLI conventions: api-and-cli.md
      - Colour policy: colour.md
      - Accuracy targets and ambiguous pixels: accuracy-targets.md
      - Mesh files and assets: assets.md
      - PNG output: png.md
      - BRDF checks: brdf-check.md
      - Refinement studies: study.md
  - Explanation:
      - The illumination model: explanation/model.md
      - Gouraud vs Phong: explanation/gouraud-vs-phong.md
      - BRDFs and Cook–Torrance: explanation/brdf.md
      - The reference rasterizer: explanation/reference-rasterizer.md
      - Architecture: architecture.md
      - Source layout: explanation/layout.md
      - Design: design.md
      - Conventions and depth: explanation/conventions.md
      - Skipping work: explanation/skipping.md
      - Numerical stability: explanation/stability.md
      - Float error: float-error.md
      - Stress suite: stress.md
      - Conformance (PyTorch3D): conformance.md
  - API reference:
      - api/index.md
      - glshade: api/glshade.md
      - glshade.brdf: api/glshade-brdf.md
      - glshade.batch: api/glshade-batch.md
      - glshade.testing: api/glshade-testing.md
      - glshade.study: api/glshade-study.md
      - glshade.accuracy: api/glshade-accuracy.md
  - Benchmarks:
      - bench/index.md
      - Speed: bench/speed.md
      - Accuracy sweep: bench/accuracy.md
      - Accuracy (GL vs reference): accuracy.md
      - Batch throughput: bench/batch.md
      - Textures: bench/textures.md
      - Pytest plugin cost: bench/plugin.md
      - PNG encoders: bench/png.md
      - Adaptive shading: bench/adaptive.md
      - Tiled light lists: bench/tiled-lights.md
      - BRDF tables: brdf/tables.md
      - Arbitrary BRDFs: brdf/arbitrary.md
      - Cook–Torrance: brdf/cook-torrance-section.md
