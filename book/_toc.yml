# Chapters follow the note's sections; executed notebooks are placed under notebooks/ at build time.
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
          - file: notebooks/05_test_conditions
      - file: theory
        sections:
          - file: notebooks/01_cpmax
          - file: panel_method
          - file: notebooks/07b_panel_convergence
          - file: pressure_laws
            sections:
              - file: notebooks/07c_pressure_laws
      - file: results
        sections:
          - file: notebooks/06_flowfield_fig04
          - file: notebooks/07_aerodynamics_fig05_08
      - file: dynamics
        sections:
          - file: notebooks/04_table1
          - file: notebooks/08_motion_fig09_11
          - file: notebooks/08b_allen_eggers
      - file: concluding
      - file: references
  - caption: Reproduction
    chapters:
      - file: figures
      - file: assumptions
        sections:
          - file: notebooks/10_assumptions_table
      - file: reconstruction
        sections:
          - file: notebooks/11_reconstruction
      - file: notebooks/99_scorecard
      - file: notebooks/09_explorer
  - caption: Beyond the note
    chapters:
      - file: own_body
