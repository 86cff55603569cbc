"""Stage 2, training: the loop, the precision it computes in, and its optimizer."""
