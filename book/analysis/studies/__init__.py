"""Studies beyond the paper's own figures: each module computes DataFrames that the book's chapters
draw with :mod:`analysis.figures` (analysis here, drawing there)."""
