# The user documentation and the API reference of the Python package, built from the
# docstrings (the compiled module's from its type stubs, python/dany/_dany.pyi).
#   mkdocs build --strict        (CI: warnings are errors)
#   mkdocs serve                 (a local preview)
site_name: Dany
site_description: Balance and walking of small biped robots
docs_dir: docs
site_dir: site
theme:
  name: readthedocs
nav:
  - Home: index.md
  - The chapter, equation by equation: equations.md
  - The default robot and the world: robot.md
  - The dynamic walk: dynamic-walk.md
  - The balance loop on a microcontroller: firmware.md
  - The robot's hardware: hardware.md
  - API reference:
      - dany.walk: api/walk.md
      - dany.balance: api/balance.md
      - dany.results: api/results.md
      - dany.walk_sagittal: api/walk_sagittal.md
      - dany.sim: api/sim.md
      - dany.fuzzy: api/fuzzy.md
      - dany.control: api/control.md
      - dany.zmp: api/zmp.md
      - dany.trajectory: api/trajectory.md
      - dany.kinematics: api/kinematics.md
      - dany.config: api/config.md
      - dany.models: api/models.md
      - dany.plot: api/plot.md
      - dany.sweep: api/sweep.md
      - dany.tune: api/tune.md
      - dany.robot: api/robot.md
      - dany.firmware: api/firmware.md
      - dany.design: api/design.md
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          options:
            docstring_style: numpy
            # The classes document their constructor's parameters (pyo3's __new__, which
            # griffe does not match with the class docstring); tests/test_docs.py checks
            # every documented parameter against the runtime signature instead.
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_source: false
            members_order: source
            inherited_members: true
            show_signature_annotations: true
            # The wrappers of the compiled functions (functools.wraps) carry their docs
            # at run time only: the package is imported and inspected.
            force_inspection: true
            separate_signature: true
            filters: public
            show_root_heading: true
            heading_level: 1
