# Table of contents: chapters in reading order.
format: jb-book
root: book/intro
parts:
  - caption: The paper, step by step
    chapters:
      - file: book/mass_loss_laws
      - file: book/rederivation
      - file: book/procedure
      - file: book/verification
      - file: book/fig4_mass_loss
      - file: book/fig5_depth
      - file: book/fig6_7_nose_shapes
  - caption: Beyond the paper
    chapters:
      - file: book/decomposition
      - file: book/artefact
      - file: book/admissible
      - file: book/convergence_map
      - file: book/beyond_validation
      - file: book/calibration
      - file: book/beyond_sensitivity
      - file: book/verdicts
      - file: book/tutorial_predict
  - caption: Appendices
    chapters:
      - file: book/appendix_data
      - file: book/deviations
      - file: book/appendix_rerun
      - file: book/appendix_environment
      - file: book/appendix_performance
      - file: book/bibliography
