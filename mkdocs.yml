site_name: facerig
site_description: Expression-driven facial wrinkle animation
docs_dir: docs
# the API reference's griffe extension is not a page
exclude_docs: |
  *.py
# The manual builds into a temporary folder (tests/test_docs.py) or wherever -d points.
site_dir: build/site
use_directory_urls: false
theme:
  name: mkdocs
  navigation_depth: 3
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - admonition
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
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
              - docs/sphinx_roles.py:SphinxRoles
            docstring_style: numpy
            show_submodules: true
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_object_full_path: false
            show_signature_annotations: false
            separate_signature: false
            members_order: source
            heading_level: 1
            filters: ["!^_"]
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Using facerig:
      - Command line: cli.md
      - Blend methods: blend-methods.md
      - Rigs: rigs.md
      - Animation curves: curves.md
      - The frame engine: engine.md
      - Baking sequences: bake.md
      - Turntables and review: review.md
      - Strain maps: strain.md
      - Rigs fitted to a head: autorig.md
      - Folds and tension: folds-and-tension.md
      - Game assets: gamekit.md
      - Wrinkles in Blender: blender.md
      - The demo face: demo-face.md
  - Reference:
      - Conventions: conventions.md
      - When things go wrong: troubleshooting.md
      - Speed: speed.md
      - Development and tests: development.md
  - API reference:
      - Overview: api/index.md
      - facerig.errors: api/errors.md
      - facerig.maps: api/maps.md
      - facerig.io: api/io.md
      - facerig.curves: api/curves.md
      - facerig.rig: api/rig.md
      - facerig.engine: api/engine.md
      - facerig.heads: api/heads.md
      - facerig.gl: api/gl.md
      - facerig.workers: api/workers.md
      - facerig.batch: api/batch.md
      - facerig.review: api/review.md
      - facerig.gamekit: api/gamekit.md
      - facerig.blender: api/blender.md
      - facerig.paper: api/paper.md
      - facerig.demo: api/demo.md
      - facerig.autorig: api/autorig.md
      - facerig.cli: api/cli.md
