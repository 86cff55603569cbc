"""Stage 4, reporting: Table 1 and the comparisons with the paper, rendered in one way, and the
figures."""
