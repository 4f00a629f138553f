# Chapters follow the note's sections; executed notebooks are placed under notebooks/ at build time.
# Part 1 is the note's own length; what the note did not do is in the part "Beyond the note".
format: jb-book
root: intro
parts:
  - caption: The note, section by section
    chapters:
      - file: summary
      - file: introduction
      - file: symbols
      - file: apparatus
        sections:
          - file: notebooks/02_models_fig01_02
          - file: notebooks/03_configurations_fig03
      - file: theory
        sections:
          - file: notebooks/01_cpmax
      - file: results
        sections:
          - file: notebooks/06_flowfield_fig04
          - file: notebooks/07_aerodynamics_fig05_08
      - file: dynamics
        sections:
          - file: notebooks/04_table1
          - file: notebooks/08_motion_fig09_11
      - file: concluding
      - file: references
  - caption: The reproduction's answer
    chapters:
      - file: notebooks/99_scorecard
      - file: figures
      - file: assumptions
        sections:
          - file: notebooks/10_assumptions_table
  - caption: Beyond the note
    chapters:
      - file: beyond
      - file: computing
        sections:
          - file: notebooks/05_test_conditions
      - file: panel_method
        sections:
          - file: notebooks/07b_panel_convergence
      - file: pressure_laws
        sections:
          - file: notebooks/07c_pressure_laws
      - file: notebooks/08b_allen_eggers
      - file: reconstruction
        sections:
          - file: notebooks/11_reconstruction
      - file: notebooks/09_explorer
      - file: own_body
      - file: citation
  - caption: API reference
    chapters:
      - file: api/index
        sections:
          - file: api/core
          - file: api/flow
          - file: api/geometry
          - file: api/atmosphere
          - file: api/aero
          - file: api/aerotable
          - file: api/motion
          - file: api/note
          - file: api/claims
          - file: api/study
          - file: api/publish
