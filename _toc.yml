# Table of contents: chapters in reading order.
format: jb-book
root: book/intro
chapters:
  - file: book/mass_loss_laws
